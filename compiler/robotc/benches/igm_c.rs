//! The generated C inverse geometric model of the RX-90 (every solution: 8 in general position)
//! against its generated C direct model `fgm`, both compiled `cc -O2` into one driver and timed
//! in the same process with short interleaved batches.
//!
//! - The IGM: `std/robots/rx90.symo`, the automatic choice of `robotc_models` (Pieper where it
//!   applies, else Paul), emitted by `robotc_codegen::igm::c`;
//! - the fgm: `robotc model … --model fgm --format c`;
//! - before timing, for every pose of the run (the fgm at seeded random q): the IGM's solutions
//!   hold q (to 1e-9, angles modulo 2π); the driver prints how many solutions it found.
//!
//! Prints the median time per call of each over the batches and their ratio. Run with
//! `cargo bench -p robotc --bench igm_c` (needs cc).

use std::path::Path;
use std::process::Command;

use robotc_models::inverse_geometric::{Choice, Request, automatic, problem};

#[path = "../../test-support/igm.rs"]
mod igm_program;

const ROBOTC: &str = env!("CARGO_BIN_EXE_robotc");

/// The timing driver (C99): `@IGM@`, `@FGM@` the functions, `@FILL_FGM@` / `@FILL_IGM@` the
/// statements that fill their inputs.
const DRIVER: &str = r#"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "@IGM_HEADER@"
#include "@FGM_HEADER@"

#define K 64
#define MAX @MAX@
#define N @N@

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double wrapped(double x) {
    return fabs(remainder(x, 2.0 * 3.141592653589793));
}

int main(void) {
    static double qs[K][N], fin[K][@NFGM@], iin[K][@NIGM@];
    double out[12], q[MAX][N];
    unsigned mask[MAX];
    unsigned long long seed = 88172645463325252ull;
    int i, j, k, total = 0;
    for (i = 0; i < K; i++) {
        for (j = 0; j < N; j++) {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            qs[i][j] = -3.0 + 6.0 * (double)(seed >> 11) / 9007199254740992.0;
        }
        @FILL_FGM@
        @FGM@(fin[i], out);
        @IGM@_defaults(iin[i]);
        @FILL_IGM@
        {
            const int c = @IGM@(iin[i], q, mask, NULL);
            double best = 1e300;
            for (k = 0; k < c; k++) {
                double e = 0.0;
                for (j = 0; j < N; j++) e = fmax(e, wrapped(q[k][j] - qs[i][j]));
                best = fmin(best, e);
            }
            total += c;
            if (!(best <= 1e-9)) {
                printf("pose %d: q is not among the %d solutions (closest %.3g)\n", i, c, best);
                return 1;
            }
        }
    }
    printf("%d poses: q among the solutions of each, %d solutions in all (%.2f per pose)\n", K, total, (double)total / K);
    /* batches of about the same duration (the IGM costs some 20 fgm calls), short enough that a
       preemption on a loaded machine spoils few of them */
    enum { BATCH_IGM = 128, BATCH_FGM = 2048, REPEATS = 201 };
    double t_igm[REPEATS], t_fgm[REPEATS], sink = 0;
    for (k = 0; k < REPEATS; k++) {
        double t0 = now();
        for (i = 0; i < BATCH_IGM; i++) {
            sink += @IGM@(iin[i % K], q, mask, NULL);
            sink += q[0][0];
        }
        double t1 = now();
        for (i = 0; i < BATCH_FGM; i++) {
            @FGM@(fin[i % K], out);
            sink += out[0];
        }
        double t2 = now();
        t_igm[k] = (t1 - t0) / BATCH_IGM * 1e9;
        t_fgm[k] = (t2 - t1) / BATCH_FGM * 1e9;
    }
    qsort(t_igm, REPEATS, sizeof(double), cmp);
    qsort(t_fgm, REPEATS, sizeof(double), cmp);
    printf("generated C IGM (every solution): median %.1f ns/call [q1 %.1f, q3 %.1f]\n", t_igm[REPEATS / 2],
           t_igm[REPEATS / 4], t_igm[3 * REPEATS / 4]);
    printf("generated C fgm:                  median %.1f ns/call [q1 %.1f, q3 %.1f]\n", t_fgm[REPEATS / 2],
           t_fgm[REPEATS / 4], t_fgm[3 * REPEATS / 4]);
    printf("ratio IGM/fgm: %.2f (sink %g)\n", t_igm[REPEATS / 2] / t_fgm[REPEATS / 2], sink);
    return 0;
}
"#;

/// The pose input `name` (`SX` … `PZ`) as an entry of the fgm's output T0T6 (row-major 3×4).
fn pose_entry(name: &str) -> Option<usize> {
    let col = "SNAP".find(name.chars().next()?)?;
    let row = "XYZ".find(name.chars().nth(1)?)?;
    (name.len() == 2).then_some(row * 4 + col)
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path = root.join("std/robots/rx90.symo");
    let db = robotc_db::RootDatabase::new();
    let text = std::fs::read_to_string(&path).expect("rx90.symo");
    let file = robotc_db::SourceFile::new(&db, path.display().to_string(), String::new(), text);
    let loc = robotc_db::queries::robots(&db, file)[0];
    let robot = robotc_db::queries::robot_ir(&db, loc).clone().expect("the RX-90 lowers");
    let prob = problem(&robot, &Request::default()).expect("the RX-90's IGM problem");
    let cf = match automatic(&prob) {
        Ok(Choice::ClosedForm(cf)) => cf,
        Ok(Choice::General(why)) => panic!("no closed form for the RX-90: {why}"),
        Err(r) => panic!("no closed form for the RX-90: {r}"),
    };
    let program = igm_program::program(&cf);
    println!(
        "RX-90 IGM by {} ({} solutions in general position): {}",
        program.method(),
        program.max_solutions(),
        robotc_codegen::igm::listing::emit(&program)
            .lines()
            .find(|l| l.starts_with("Number of operations"))
            .unwrap_or("")
    );
    let dir = std::env::temp_dir().join(format!("robotc-bench-igm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let code = robotc_codegen::igm::c::emit(&program);
    std::fs::write(dir.join(&code.header_name), &code.header).unwrap();
    std::fs::write(dir.join(&code.source_name), &code.source).unwrap();
    // the fgm through the CLI, its inputs by name from its JSON
    let model = |format: &str, out: Option<&Path>| {
        let mut cmd = Command::new(ROBOTC);
        cmd.args(["model", path.to_str().unwrap(), "--model", "fgm", "--format", format]);
        if let Some(o) = out {
            cmd.args(["-o", o.to_str().unwrap()]);
        }
        let r = cmd.output().expect("robotc runs");
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        String::from_utf8(r.stdout).unwrap()
    };
    let json: serde_json::Value = serde_json::from_str(&model("json", None)).unwrap();
    let outputs: Vec<&str> = json["outputs"].as_array().unwrap().iter().map(|o| o.as_str().unwrap()).collect();
    assert_eq!(outputs.len(), 12, "the fgm gives T0T6's three rows: {outputs:?}");
    model("c", Some(&dir));
    let fgm_header = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .find(|n| n.ends_with("_fgm.h"))
        .expect("the fgm header");
    let fgm = fgm_header.trim_end_matches(".h").to_string();
    let inputs = program.inputs();
    let default = |name: &str| {
        let v = inputs.iter().find(|i| i.name == name).and_then(|i| i.value);
        v.unwrap_or_else(|| panic!("the fgm input {name} is neither a joint nor a parameter with a value"))
    };
    let mut fill_fgm = String::new();
    for (k, name) in json["inputs"].as_array().unwrap().iter().map(|i| i["name"].as_str().unwrap()).enumerate() {
        let value = match program.unknowns.iter().position(|u| u.name == name) {
            Some(j) => format!("qs[i][{j}]"),
            None => format!("{:?}", default(name)),
        };
        fill_fgm.push_str(&format!("fin[i][{k}] = {value};\n        "));
    }
    let mut fill_igm = String::new();
    for (k, inp) in inputs.iter().enumerate() {
        if let Some(e) = pose_entry(&inp.name) {
            fill_igm.push_str(&format!("iin[i][{k}] = out[{e}];\n        "));
        }
    }
    let driver = DRIVER
        .replace("@IGM_HEADER@", &code.header_name)
        .replace("@FGM_HEADER@", &fgm_header)
        .replace("@MAX@", &program.max_solutions().to_string())
        .replace("@N@", &program.unknowns.len().to_string())
        .replace("@NFGM@", &json["inputs"].as_array().unwrap().len().to_string())
        .replace("@NIGM@", &inputs.len().to_string())
        .replace("@FILL_FGM@", &fill_fgm)
        .replace("@FILL_IGM@", &fill_igm)
        .replace("@FGM@", &format!("{fgm}_array"))
        .replace("@IGM@", &code.function);
    std::fs::write(dir.join("bench.c"), driver).unwrap();
    let cc = Command::new("cc")
        .args(["-std=gnu99", "-O2", "-o", "bench", "bench.c", &code.source_name, &format!("{fgm}.c"), "-lm"])
        .current_dir(&dir)
        .output()
        .expect("cc runs");
    assert!(cc.status.success(), "{}", String::from_utf8_lossy(&cc.stderr));
    let run = Command::new(dir.join("bench")).output().expect("the benchmark runs");
    print!("{}", String::from_utf8_lossy(&run.stdout));
    assert!(run.status.success(), "the generated IGM does not give back the configurations");
    let _ = std::fs::remove_dir_all(&dir);
}
