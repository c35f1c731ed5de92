//! The `.pau` / `.pie` text, as SYMORO+ prints an inverse geometric model: the header, the
//! preamble, then per step its unknowns, its equation type (table 2.1 or 2.2) and form, its
//! source, the equations identified, the intermediates, the conditions of existence, the
//! degenerate case, each branch (`t1=atan2(...)`, with its label and the denominators it needs)
//! or the polynomial and the values over its roots; then the operation count of everything
//! listed, each expression counted as printed.
//!
//! ```text
//! (* Step 1: t2, type 8 of table 2.1: X Ci + Y C(i+j) = Z1, X Si + Y S(i+j) = Z2 *)
//! (* from U0(1,4), U0(2,4) *)
//! W2=...
//! (* condition: D2 >= 0: W2^2 <= 1 *)
//! (* branch + (if L1 L2 != 0): *)
//! t2=atan2(sqrt(D2), W2)
//!
//! Number of operations : 40 '+' or '-', 61 '*' or '/'
//! Functions : 4 sin, 4 cos, 2 sqrt, 6 atan2
//! ```

use robotc_symbolic::count_ops_tree;

use super::share::Before;
use super::{Program, Solve};

/// The listing text, of the program with its work shared ([`super::share`]).
pub fn emit(p: &Program<'_>) -> String {
    let inputs = p.inputs();
    let head = p.describe(&|i| inputs[i].name.clone());
    p.shared(|p, before| text(p, before, &head))
}

fn text(p: &Program<'_>, before: &Before, head: &[String]) -> String {
    let g = p.graph;
    let mut s = String::new();
    for line in head {
        s.push_str(&format!("(* {line} *)\n"));
    }
    if !p.preamble.is_empty() {
        s.push_str("\n(* U0 = Z^-1 fTEd E^-1 (2.7) *)\n");
        for n in &p.preamble {
            s.push_str(&format!("{}={}\n", n.name, g.display(n.expr)));
        }
    }
    for (k, (st, shared)) in p.steps.iter().zip(before).enumerate() {
        let solves: Vec<&str> = st.solves.iter().map(|&u| p.unknowns[u].name.as_str()).collect();
        let form = st.equation.form().map(|f| format!(": {f}")).unwrap_or_default();
        s.push_str(&format!("\n(* Step {}: {}, {}{form} *)\n", k + 1, solves.join(", "), st.equation.name()));
        s.push_str(&format!("(* from {} *)\n", st.source));
        for (l, r) in &st.equations {
            s.push_str(&format!("(* {} = {} *)\n", g.display(*l), g.display(*r)));
        }
        for n in &st.intermediates {
            s.push_str(&format!("{}={}\n", n.name, g.display(n.expr)));
        }
        for guard in &st.guards {
            s.push_str(&format!("(* condition: {} >= 0: {} *)\n", g.symbol_info(guard.symbol).name, guard.text));
        }
        if let Some(f) = &st.free {
            let zero: Vec<String> = f.zero.iter().map(|&z| format!("{} = 0", g.display(z))).collect();
            s.push_str(&format!(
                "(* degenerate case: if {}: {}; {}=0 *)\n",
                zero.join(" and "),
                f.text,
                p.unknowns[f.unknown].name
            ));
        }
        let needs = |nonzero: &[(robotc_symbolic::ExprId, String)]| -> String {
            if nonzero.is_empty() {
                String::new()
            } else {
                let t: Vec<&str> = nonzero.iter().map(|(_, t)| t.as_str()).collect();
                format!(" (if {})", t.join(", "))
            }
        };
        if !shared.is_empty() {
            s.push_str("(* shared by the branches: *)\n");
            for n in shared {
                s.push_str(&format!("{}={}\n", n.name, g.display(n.expr)));
            }
        }
        match &st.solve {
            Solve::Branches(bs) => {
                for b in bs {
                    s.push_str(&format!("(* branch {}{}: *)\n", b.label, needs(&b.nonzero)));
                    for (&u, &v) in st.solves.iter().zip(&b.values) {
                        s.push_str(&format!("{}={}\n", p.unknowns[u].name, g.display(v)));
                    }
                }
            }
            Solve::Roots(r) => {
                let x = &g.symbol_info(r.root).name;
                let d = r.coefficients.len().saturating_sub(1);
                let terms: Vec<String> = r
                    .coefficients
                    .iter()
                    .enumerate()
                    .map(|(i, &c)| match d - i {
                        0 => format!("({})", g.display(c)),
                        1 => format!("({})*{x}", g.display(c)),
                        e => format!("({})*{x}^{e}", g.display(c)),
                    })
                    .collect();
                s.push_str(&format!("(* {x} = each real root of {} = 0 *)\n", terms.join(" + ")));
                if r.half_angle {
                    s.push_str(&format!(
                        "(* {x} = tan({}/2): when the leading coefficient vanishes, {}=pi *)\n",
                        p.unknowns[st.solves[0]].name, p.unknowns[st.solves[0]].name
                    ));
                }
                s.push_str(&format!("(* for each root{}: *)\n", needs(&r.nonzero)));
                for (&u, &v) in st.solves.iter().zip(&r.values) {
                    s.push_str(&format!("{}={}\n", p.unknowns[u].name, g.display(v)));
                }
            }
        }
    }
    s.push('\n');
    let mut all = p.expressions();
    all.extend(before.iter().flatten().map(|n| n.expr));
    s.push_str(&count_ops_tree(g, &all).to_string());
    s.push('\n');
    let polynomials = p.steps.iter().filter(|st| matches!(st.solve, Solve::Roots(_))).count();
    if polynomials > 0 {
        s.push_str(&format!("plus the real roots of {polynomials} polynomial(s) of degree <= 4 on each path\n"));
    }
    s
}
