//! The generated C inverse dynamics of the RX-90 against a plain numeric Newton–Euler (RNEA),
//! both compiled `-O3 -march=native` by gcc into one program and timed in the same process.
//!
//! - The robot: `std/robots/rx90.symo` with the numeric inertial parameters and gravity of
//!   `tests/fixtures/pinocchio/rx90_reference.json` (no friction, rotor inertia or wrench), so the
//!   generator folds every constant, as SYMORO+ does with numeric parameters;
//! - the generated code: `robotc model … --model dyn --format c`;
//! - the baseline: a textbook RNEA in C over arrays (the guide's (3.46)–(3.55) with general
//!   rotation matrices, no customisation), written here;
//! - both are checked against each other and against the reference torques before timing.
//!
//! Prints the median time per call of each over repeated batches, and their ratio. Run with
//! `cargo bench -p robotc --bench generated_c` (needs gcc). The peer anchor on this machine
//! kind is Pinocchio's C++ RNEA at 667 ns per call (tests/fixtures/pinocchio/README.md).

use std::path::Path;
use std::process::Command;

const ROBOTC: &str = env!("CARGO_BIN_EXE_robotc");

/// The RX-90 description with the reference's numeric parameters.
fn numeric_rx90(root: &Path, data: &serde_json::Value) -> String {
    let text = std::fs::read_to_string(root.join("std/robots/rx90.symo")).expect("rx90.symo");
    let g = data["gravity_base"].as_array().unwrap();
    let gravity = format!(
        "gravity [{} m/s^2, {} m/s^2, {} m/s^2]",
        g[0].as_f64().unwrap(),
        g[1].as_f64().unwrap(),
        g[2].as_f64().unwrap()
    );
    let mut links = String::new();
    for l in data["inertial_symoro"].as_array().unwrap() {
        let j = l["j"].as_u64().unwrap();
        links.push_str(&format!("    link j{j} {{\n"));
        for (p, unit) in
            [("XX", "kg*m^2"), ("XY", "kg*m^2"), ("XZ", "kg*m^2"), ("YY", "kg*m^2"), ("YZ", "kg*m^2"), ("ZZ", "kg*m^2")]
                .into_iter()
                .chain([("MX", "kg*m"), ("MY", "kg*m"), ("MZ", "kg*m"), ("M", "kg")])
        {
            links.push_str(&format!("        {p} = {} {unit}\n", l[p].as_f64().unwrap()));
        }
        links.push_str("        IA = 0 kg*m^2\n        FV = 0\n        FS = 0\n    }\n");
    }
    let body = text.replace("gravity [0, 0, G3]", &gravity);
    let end = body.rfind('}').expect("robot block");
    format!("{}{links}}}\n", &body[..end])
}

/// The baseline RNEA and the timing driver (C99).
const DRIVER: &str = r#"
#include <math.h>
#include <stdio.h>
#include <time.h>
#include "@HEADER@"

#define N 6
static const double ALPHA[N] = @ALPHAS@, DIST[N] = @DISTS@, R[N] = @RS@, OFFSET[N] = @OFFSETS@;
static const double MASS[N] = @MASSES@, MS[N][3] = @FIRST_MOMENTS@, J[N][3][3] = @INERTIAS@;
static const double GRAVITY[3] = @GRAVITY_VALUES@;

static void cross(const double a[3], const double b[3], double c[3]) {
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

/* jAi (the transpose of iAj of (1.1)) applied to x */
static void rot_back(const double A[3][3], const double x[3], double y[3]) {
    for (int r = 0; r < 3; r++) y[r] = A[0][r] * x[0] + A[1][r] * x[1] + A[2][r] * x[2];
}

static void rot(const double A[3][3], const double x[3], double y[3]) {
    for (int r = 0; r < 3; r++) y[r] = A[r][0] * x[0] + A[r][1] * x[1] + A[r][2] * x[2];
}

/* A plain serial revolute RNEA, (3.46)-(3.55) with full matrices. */
static void rnea(const double q[N], const double qd[N], const double qdd[N], double tau[N]) {
    double A[N][3][3], P[N][3], w[N][3], wp[N][3], vp[N][3], F[N][3], No[N][3];
    double w0[3] = {0, 0, 0}, wp0[3] = {0, 0, 0}, vp0[3] = {-GRAVITY[0], -GRAVITY[1], -GRAVITY[2]};
    for (int j = 0; j < N; j++) {
        double t = q[j] + OFFSET[j], ct = cos(t), st = sin(t), ca = cos(ALPHA[j]), sa = sin(ALPHA[j]);
        double M[3][3] = {{ct, -st, 0}, {ca * st, ca * ct, -sa}, {sa * st, sa * ct, ca}};
        for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) A[j][r][c] = M[r][c];
        P[j][0] = DIST[j];
        P[j][1] = -R[j] * sa;
        P[j][2] = R[j] * ca;
        const double *wi = j ? w[j - 1] : w0, *wpi = j ? wp[j - 1] : wp0, *vpi = j ? vp[j - 1] : vp0;
        double wa[3], x[3], y[3], z[3];
        rot_back(A[j], wi, wa);
        w[j][0] = wa[0];
        w[j][1] = wa[1];
        w[j][2] = wa[2] + qd[j];
        rot_back(A[j], wpi, x);
        wp[j][0] = x[0] + wa[1] * qd[j];
        wp[j][1] = x[1] - wa[0] * qd[j];
        wp[j][2] = x[2] + qdd[j];
        /* iV.i + iw.i x iPj + iwi x (iwi x iPj) */
        cross(wpi, P[j], x);
        cross(wi, P[j], y);
        cross(wi, y, z);
        for (int r = 0; r < 3; r++) y[r] = vpi[r] + x[r] + z[r];
        rot_back(A[j], y, vp[j]);
        double jw[3], wjw[3], c1[3], c2[3];
        for (int r = 0; r < 3; r++) jw[r] = J[j][r][0] * w[j][0] + J[j][r][1] * w[j][1] + J[j][r][2] * w[j][2];
        cross(w[j], jw, wjw);
        for (int r = 0; r < 3; r++)
            No[j][r] = J[j][r][0] * wp[j][0] + J[j][r][1] * wp[j][1] + J[j][r][2] * wp[j][2] + wjw[r];
        cross(wp[j], MS[j], c1);
        cross(w[j], MS[j], y);
        cross(w[j], y, c2);
        for (int r = 0; r < 3; r++) F[j][r] = MASS[j] * vp[j][r] + c1[r] + c2[r];
    }
    double f[3] = {0, 0, 0}, n[3] = {0, 0, 0};
    for (int j = N - 1; j >= 0; j--) {
        double fj[3], nj[3], x[3], y[3];
        if (j < N - 1) {
            rot(A[j + 1], f, x);
            rot(A[j + 1], n, y);
        } else {
            x[0] = x[1] = x[2] = y[0] = y[1] = y[2] = 0;
        }
        double pxf[3], msxv[3];
        cross(j < N - 1 ? P[j + 1] : (const double[3]){0, 0, 0}, x, pxf);
        cross(MS[j], vp[j], msxv);
        for (int r = 0; r < 3; r++) {
            fj[r] = F[j][r] + x[r];
            nj[r] = No[j][r] + y[r] + pxf[r] + msxv[r];
        }
        tau[j] = nj[2];
        for (int r = 0; r < 3; r++) {
            f[r] = fj[r];
            n[r] = nj[r];
        }
    }
}

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#include <stdlib.h>
int main(void) {
    static const double q[N] = @Q@, qd[N] = @QD@, qdd[N] = @QDD@, tau_ref[N] = @TAU@;
    double in[@NIN@], out[N], tau[N];
    fill_inputs(in, q, qd, qdd);
    @GENERATED@(in, out);
    rnea(q, qd, qdd, tau);
    double err = 0;
    for (int j = 0; j < N; j++) {
        err = fmax(err, fabs(out[j] - tau_ref[j]));
        err = fmax(err, fabs(tau[j] - tau_ref[j]));
    }
    printf("max |tau - reference| %.3g\n", err);
    if (err > 1e-9) return 1;
    enum { BATCH = 20000, REPEATS = 31 };
    double t_gen[REPEATS], t_rnea[REPEATS], sink = 0;
    volatile double jitter = 1e-9;
    for (int k = 0; k < REPEATS; k++) {
        double qq[N];
        for (int j = 0; j < N; j++) qq[j] = q[j] + jitter * k;
        fill_inputs(in, qq, qd, qdd);
        double t0 = now();
        for (int i = 0; i < BATCH; i++) {
            in[0] += 1e-12;
            @GENERATED@(in, out);
            sink += out[0];
        }
        double t1 = now();
        for (int i = 0; i < BATCH; i++) {
            qq[0] += 1e-12;
            rnea(qq, qd, qdd, tau);
            sink += tau[0];
        }
        double t2 = now();
        t_gen[k] = (t1 - t0) / BATCH * 1e9;
        t_rnea[k] = (t2 - t1) / BATCH * 1e9;
    }
    qsort(t_gen, REPEATS, sizeof(double), cmp);
    qsort(t_rnea, REPEATS, sizeof(double), cmp);
    printf("generated C dyn: median %.1f ns/call [q1 %.1f, q3 %.1f]\n", t_gen[REPEATS / 2], t_gen[REPEATS / 4],
           t_gen[3 * REPEATS / 4]);
    printf("plain C RNEA:    median %.1f ns/call [q1 %.1f, q3 %.1f]\n", t_rnea[REPEATS / 2], t_rnea[REPEATS / 4],
           t_rnea[3 * REPEATS / 4]);
    printf("ratio plain/generated: %.2f; Pinocchio anchor 667 ns: ratio %.2f (sink %g)\n",
           t_rnea[REPEATS / 2] / t_gen[REPEATS / 2], 667.0 / t_gen[REPEATS / 2], sink);
    return 0;
}
"#;

fn c_array(v: impl IntoIterator<Item = f64>) -> String {
    let items: Vec<String> = v.into_iter().map(|x| format!("{x:?}")).collect();
    format!("{{{}}}", items.join(", "))
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let data: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.join("tests/fixtures/pinocchio/rx90_reference.json")).expect("reference data"),
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("robotc-bench-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let symo = dir.join("rx90_numeric.symo");
    std::fs::write(&symo, numeric_rx90(&root, &data)).unwrap();
    let model = |format: &str, out: Option<&Path>| {
        let mut cmd = Command::new(ROBOTC);
        cmd.args(["model", symo.to_str().unwrap(), "--model", "dyn", "--format", format]);
        if let Some(o) = out {
            cmd.args(["-o", o.to_str().unwrap()]);
        }
        let r = cmd.output().expect("robotc runs");
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        String::from_utf8(r.stdout).unwrap()
    };
    let listing = model("listing", None);
    let count = listing.lines().find(|l| l.starts_with("Number of operations")).unwrap_or("").to_string();
    println!("RX-90 dyn with numeric parameters: {count}");
    let json: serde_json::Value = serde_json::from_str(&model("json", None)).unwrap();
    let inputs: Vec<String> =
        json["inputs"].as_array().unwrap().iter().map(|i| i["name"].as_str().unwrap().to_string()).collect();
    model("c", Some(&dir));
    let header = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .find(|n| n.ends_with(".h"))
        .expect("a header");
    let stem = header.trim_end_matches(".h");
    // the array inputs by name: tj, QPj, QDPj (and the declared D3, RL4)
    let mut fill =
        String::from("static void fill_inputs(double *in, const double *q, const double *qd, const double *qdd) {\n");
    for (k, name) in inputs.iter().enumerate() {
        let value = if let Some(j) = name.strip_prefix("QDP") {
            format!("qdd[{} - 1]", j)
        } else if let Some(j) = name.strip_prefix("QP") {
            format!("qd[{} - 1]", j)
        } else if let Some(j) = name.strip_prefix('t') {
            format!("q[{} - 1]", j)
        } else if name == "D3" || name == "RL4" {
            "0.45".to_string()
        } else {
            panic!("unexpected input {name}")
        };
        fill.push_str(&format!("    in[{k}] = {value};\n"));
    }
    fill.push_str("}\n");
    let geometry = data["geometry"].as_array().unwrap();
    let col = |key: &str| c_array(geometry.iter().map(|r| r[key].as_f64().unwrap()));
    let links = data["inertial_symoro"].as_array().unwrap();
    let p = |l: &serde_json::Value, k: &str| l[k].as_f64().unwrap();
    let inertias: Vec<String> = links
        .iter()
        .map(|l| {
            format!(
                "{{{{{}, {}, {}}}, {{{}, {}, {}}}, {{{}, {}, {}}}}}",
                p(l, "XX"),
                p(l, "XY"),
                p(l, "XZ"),
                p(l, "XY"),
                p(l, "YY"),
                p(l, "YZ"),
                p(l, "XZ"),
                p(l, "YZ"),
                p(l, "ZZ")
            )
        })
        .collect();
    let moments: Vec<String> =
        links.iter().map(|l| format!("{{{}, {}, {}}}", p(l, "MX"), p(l, "MY"), p(l, "MZ"))).collect();
    let case = &data["cases"][0];
    let vector = |k: &str| c_array(case[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()));
    let driver = DRIVER
        .replace("@HEADER@", &header)
        .replace("@ALPHAS@", &col("alpha"))
        .replace("@DISTS@", &col("d"))
        .replace("@RS@", &col("r"))
        .replace("@OFFSETS@", &col("theta_offset"))
        .replace("@MASSES@", &c_array(links.iter().map(|l| p(l, "M"))))
        .replace("@FIRST_MOMENTS@", &format!("{{{}}}", moments.join(", ")))
        .replace("@INERTIAS@", &format!("{{{}}}", inertias.join(", ")))
        .replace(
            "@GRAVITY_VALUES@",
            &c_array(data["gravity_base"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap())),
        )
        .replace("@NIN@", &inputs.len().max(1).to_string())
        .replace("@GENERATED@", &format!("{stem}_array"))
        .replace("@TAU@", &vector("tau_rnea"))
        .replace("@QDD@", &vector("qdd"))
        .replace("@QD@", &vector("qd"))
        .replace("@Q@", &vector("q"))
        .replace("int main(void)", &format!("{fill}int main(void)"));
    std::fs::write(dir.join("bench.c"), driver).unwrap();
    let cc = Command::new("gcc")
        .args(["-std=gnu99", "-O3", "-march=native", "-o", "bench", "bench.c", &format!("{stem}.c"), "-lm"])
        .current_dir(&dir)
        .output()
        .expect("gcc runs");
    assert!(cc.status.success(), "{}", String::from_utf8_lossy(&cc.stderr));
    let run = Command::new(dir.join("bench")).output().expect("the benchmark runs");
    print!("{}", String::from_utf8_lossy(&run.stdout));
    assert!(run.status.success(), "the generated model or the baseline disagrees with the reference");
    let _ = std::fs::remove_dir_all(&dir);
}
