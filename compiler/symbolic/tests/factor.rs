//! Property tests of [`robotc_symbolic::factor`]: on random products of planted monomial
//! factors and random small polynomials in symbols and sines and cosines, the product of the
//! factors equals the input numerically, and every planted monomial factor is found.

use proptest::prelude::*;
use robotc_symbolic::{ExprId, Graph, SymbolKind, evaluate, factor};

/// A term: a coefficient and atom indices (0–2 symbols a, b, c; 3–6 sin x, cos x, sin y, cos y).
type Term = (i64, Vec<usize>);

fn term() -> impl Strategy<Value = Term> {
    ((-3i64..=3).prop_filter("non-zero", |c| *c != 0), proptest::collection::vec(0usize..7, 0..3))
}

fn poly() -> impl Strategy<Value = Vec<Term>> {
    proptest::collection::vec(term(), 1..4)
}

struct Atoms {
    atoms: Vec<ExprId>,
    syms: Vec<(robotc_symbolic::SymbolId, usize)>,
}

fn atoms(g: &mut Graph) -> Atoms {
    let names = ["a", "b", "c", "x", "y"];
    let ids: Vec<ExprId> = names
        .iter()
        .enumerate()
        .map(|(k, n)| g.var(n, if k < 3 { SymbolKind::CONSTANT } else { SymbolKind::JOINT_VAR }))
        .collect();
    let atoms = vec![ids[0], ids[1], ids[2], g.sin(ids[3]), g.cos(ids[3]), g.sin(ids[4]), g.cos(ids[4])];
    let syms = names.iter().enumerate().map(|(k, n)| (g.symbol_by_name(n).unwrap(), k)).collect();
    Atoms { atoms, syms }
}

fn build(g: &mut Graph, a: &Atoms, p: &[Term]) -> ExprId {
    let terms: Vec<ExprId> = p
        .iter()
        .map(|(c, fs)| {
            let mut xs = vec![g.int(*c)];
            xs.extend(fs.iter().map(|&k| a.atoms[k]));
            g.mul(&xs)
        })
        .collect();
    g.add(&terms)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn factors_multiply_back_and_planted_factors_are_found(
        planted in proptest::collection::vec(0usize..7, 0..4),
        polys in proptest::collection::vec(poly(), 1..4),
        points in proptest::collection::vec(proptest::collection::vec(-2.0f64..2.0, 5), 3),
    ) {
        let mut g = Graph::new();
        let a = atoms(&mut g);
        let mut fs: Vec<ExprId> = planted.iter().map(|&k| a.atoms[k]).collect();
        for p in &polys {
            fs.push(build(&mut g, &a, p));
        }
        let e = g.mul(&fs);
        let f = factor(&mut g, e);
        let back = f.to_expr(&mut g);
        for pt in &points {
            let v = evaluate(&g, &[e, back], &|s| a.syms.iter().find(|(x, _)| *x == s).map(|(_, k)| pt[*k])).unwrap();
            let tol = 1e-9 * v[0].abs().max(1.0);
            prop_assert!((v[0] - v[1]).abs() <= tol, "{} vs {}: {} vs {}", g.display(e), g.display(back), v[0], v[1]);
        }
        // the zero expression has no factors
        prop_assume!(!f.coefficient.is_zero());
        prop_assert!(
            f.count() as usize >= planted.len(),
            "{} → {} ({} factors, {} planted)", g.display(e), g.display(back), f.count(), planted.len()
        );
    }
}

#[test]
fn rx90_like_determinant() {
    // D·R·C3·S5·(D·C2 − R·S2·C3 − R·C2·S3), multiplied out
    let mut g = Graph::new();
    let (d, r) = (g.var("D3", SymbolKind::CONSTANT), g.var("RL4", SymbolKind::CONSTANT));
    let [t2, t3, t5] = ["t2", "t3", "t5"].map(|n| g.var(n, SymbolKind::JOINT_VAR));
    let (s2, c2, s3, c3, s5) = (g.sin(t2), g.cos(t2), g.sin(t3), g.cos(t3), g.sin(t5));
    let x = g.mul2(d, c2);
    let y = g.mul(&[r, s2, c3]);
    let z = g.mul(&[r, c2, s3]);
    let yz = g.add2(y, z);
    let sum = g.sub(x, yz);
    let e = g.mul(&[d, r, c3, s5, sum]);
    let mut terms = Vec::new();
    for t in [x, g.neg(y), g.neg(z)] {
        terms.push(g.mul(&[d, r, c3, s5, t]));
    }
    let expanded = g.add(&terms);
    for input in [e, expanded] {
        let f = factor(&mut g, input);
        let back = f.to_expr(&mut g);
        assert_eq!(f.count(), 5, "{}", g.display(back));
        let printed: Vec<String> = f.factors.iter().map(|(x, _)| g.display(*x).to_string()).collect();
        assert!(printed.iter().any(|p| p.contains("sin(t2 + t3)")), "{printed:?}");
    }
}
