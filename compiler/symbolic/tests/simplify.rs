//! One row per simplification rule: a builder and the expected printed form.

use robotc_symbolic::{ExprId, Graph, OpCount, SymbolKind, contract_trig, count_ops, count_ops_tree, expand_trig};

fn v(g: &mut Graph, name: &str) -> ExprId {
    g.var(name, SymbolKind::GENERIC)
}

type Builder = fn(&mut Graph) -> ExprId;

const CASES: &[(&str, Builder, &str)] = &[
    // identities
    (
        "x + 0",
        |g| {
            let (x, z) = (v(g, "x"), g.int(0));
            g.add2(x, z)
        },
        "x",
    ),
    (
        "x * 1",
        |g| {
            let (x, o) = (v(g, "x"), g.int(1));
            g.mul2(x, o)
        },
        "x",
    ),
    (
        "x * 0",
        |g| {
            let (x, z) = (v(g, "x"), g.int(0));
            g.mul2(x, z)
        },
        "0",
    ),
    (
        "x^0",
        |g| {
            let x = v(g, "x");
            g.pow(x, 0)
        },
        "1",
    ),
    (
        "x^1",
        |g| {
            let x = v(g, "x");
            g.pow(x, 1)
        },
        "x",
    ),
    (
        "constant folding",
        |g| {
            let (a, b, c) = (g.rat(1, 2), g.rat(1, 3), g.int(6));
            let s = g.add2(a, b);
            g.mul2(s, c)
        },
        "5",
    ),
    // negation
    (
        "-(-x)",
        |g| {
            let x = v(g, "x");
            let n = g.neg(x);
            g.neg(n)
        },
        "x",
    ),
    (
        "a - a",
        |g| {
            let (a, b) = (v(g, "a"), v(g, "b"));
            let s = g.mul2(a, b);
            g.sub(s, s)
        },
        "0",
    ),
    (
        "-(a + b)",
        |g| {
            let (a, b) = (v(g, "a"), v(g, "b"));
            let s = g.add2(a, b);
            g.neg(s)
        },
        "-a - b",
    ),
    (
        "(a+b) - (a+b)",
        |g| {
            let (a, b) = (v(g, "a"), v(g, "b"));
            let s = g.add2(a, b);
            g.sub(s, s)
        },
        "0",
    ),
    // collecting
    (
        "2x + 3x",
        |g| {
            let x = v(g, "x");
            let (two, three) = (g.int(2), g.int(3));
            let a = g.mul2(two, x);
            let b = g.mul2(three, x);
            g.add2(a, b)
        },
        "5*x",
    ),
    (
        "x*x",
        |g| {
            let x = v(g, "x");
            g.mul2(x, x)
        },
        "x^2",
    ),
    (
        "x^2 / x",
        |g| {
            let x = v(g, "x");
            let x2 = g.pow(x, 2);
            g.div(x2, x)
        },
        "x",
    ),
    (
        "x / x",
        |g| {
            let x = v(g, "x");
            g.div(x, x)
        },
        "1",
    ),
    (
        "(2x)^2",
        |g| {
            let x = v(g, "x");
            let t = g.int(2);
            let m = g.mul2(t, x);
            g.pow(m, 2)
        },
        "4*x^2",
    ),
    (
        "(x^2)^3",
        |g| {
            let x = v(g, "x");
            let p = g.pow(x, 2);
            g.pow(p, 3)
        },
        "x^6",
    ),
    (
        "x*y/(2*z^2)",
        |g| {
            let (x, y, z) = (v(g, "x"), v(g, "y"), v(g, "z"));
            let h = g.rat(1, 2);
            let z2 = g.pow(z, -2);
            g.mul(&[x, y, h, z2])
        },
        "x*y/(2*z^2)",
    ),
    (
        "S1*C2 - D3*S2",
        |g| {
            let (s1, c2, d3, s2) = (v(g, "S1"), v(g, "C2"), v(g, "D3"), v(g, "S2"));
            let a = g.mul2(s1, c2);
            let b = g.mul2(d3, s2);
            g.sub(a, b)
        },
        "S1*C2 - D3*S2",
    ),
    (
        "x - 1",
        |g| {
            let x = v(g, "x");
            let one = g.int(1);
            g.sub(x, one)
        },
        "x - 1",
    ),
    (
        "(a + b)*c",
        |g| {
            let (a, b, c) = (v(g, "a"), v(g, "b"), v(g, "c"));
            let s = g.add2(a, b);
            g.mul2(s, c)
        },
        "c*(a + b)",
    ),
    // sums inside products are primitive: the content goes to the coefficient
    (
        "(2a + 2b)*z",
        |g| {
            let (a, b, z) = (v(g, "a"), v(g, "b"), v(g, "z"));
            let two = g.int(2);
            let s = g.add2(a, b);
            let s2 = g.mul2(two, s);
            g.mul2(s2, z)
        },
        "2*z*(a + b)",
    ),
    (
        "(-a - b)*z",
        |g| {
            let (a, b, z) = (v(g, "a"), v(g, "b"), v(g, "z"));
            let s = g.add2(a, b);
            let n = g.neg(s);
            g.mul2(n, z)
        },
        "-z*(a + b)",
    ),
    (
        "(2a + 2b)^2",
        |g| {
            let (a, b) = (v(g, "a"), v(g, "b"));
            let two = g.int(2);
            let s = g.add2(a, b);
            let s2 = g.mul2(two, s);
            g.pow(s2, 2)
        },
        "4*(a + b)^2",
    ),
    (
        "(a/2 + b/3) / (3a + 2b)",
        |g| {
            let (a, b) = (v(g, "a"), v(g, "b"));
            let (h, t, three, two) = (g.rat(1, 2), g.rat(1, 3), g.int(3), g.int(2));
            let p = g.mul2(h, a);
            let q = g.mul2(t, b);
            let num = g.add2(p, q);
            let p = g.mul2(three, a);
            let q = g.mul2(two, b);
            let den = g.add2(p, q);
            g.div(num, den)
        },
        "1/6",
    ),
    // sqrt
    (
        "sqrt(4/9)",
        |g| {
            let r = g.rat(4, 9);
            g.sqrt(r)
        },
        "2/3",
    ),
    (
        "sqrt(2)*sqrt(2)",
        |g| {
            let t = g.int(2);
            let s = g.sqrt(t);
            g.mul2(s, s)
        },
        "2",
    ),
    (
        "1/sqrt(2)",
        |g| {
            let t = g.int(2);
            let s = g.sqrt(t);
            g.pow(s, -1)
        },
        "sqrt(2)/2",
    ),
    // exact trig values
    (
        "sin(pi/2)",
        |g| {
            let a = g.pi_times(1, 2);
            g.sin(a)
        },
        "1",
    ),
    (
        "cos(pi/2)",
        |g| {
            let a = g.pi_times(1, 2);
            g.cos(a)
        },
        "0",
    ),
    (
        "cos(pi)",
        |g| {
            let a = g.pi();
            g.cos(a)
        },
        "-1",
    ),
    (
        "sin(-pi/2)",
        |g| {
            let a = g.pi_times(-1, 2);
            g.sin(a)
        },
        "-1",
    ),
    (
        "sin(pi/6)",
        |g| {
            let a = g.pi_times(1, 6);
            g.sin(a)
        },
        "1/2",
    ),
    (
        "cos(pi/4)",
        |g| {
            let a = g.pi_times(1, 4);
            g.cos(a)
        },
        "sqrt(2)/2",
    ),
    (
        "sin(pi/3)",
        |g| {
            let a = g.pi_times(1, 3);
            g.sin(a)
        },
        "sqrt(3)/2",
    ),
    (
        "cos(2pi/3)",
        |g| {
            let a = g.pi_times(2, 3);
            g.cos(a)
        },
        "-1/2",
    ),
    (
        "sin(5pi/4)",
        |g| {
            let a = g.pi_times(5, 4);
            g.sin(a)
        },
        "-sqrt(2)/2",
    ),
    (
        "cos(pi/5) stays",
        |g| {
            let a = g.pi_times(1, 5);
            g.cos(a)
        },
        "cos(pi/5)",
    ),
    (
        "sin(th - pi/2)",
        |g| {
            let t = v(g, "th");
            let a = g.pi_times(1, 2);
            let s = g.sub(t, a);
            g.sin(s)
        },
        "-cos(th)",
    ),
    (
        "cos(th + pi/2)",
        |g| {
            let t = v(g, "th");
            let a = g.pi_times(1, 2);
            let s = g.add2(t, a);
            g.cos(s)
        },
        "-sin(th)",
    ),
    (
        "cos(th + pi)",
        |g| {
            let t = v(g, "th");
            let a = g.pi();
            let s = g.add2(t, a);
            g.cos(s)
        },
        "-cos(th)",
    ),
    // parity
    (
        "sin(-x)",
        |g| {
            let x = v(g, "x");
            let n = g.neg(x);
            g.sin(n)
        },
        "-sin(x)",
    ),
    (
        "cos(-x)",
        |g| {
            let x = v(g, "x");
            let n = g.neg(x);
            g.cos(n)
        },
        "cos(x)",
    ),
    (
        "sin(b - a) with a first",
        |g| {
            let (a, b) = (v(g, "a"), v(g, "b"));
            let d = g.sub(b, a);
            g.sin(d)
        },
        "-sin(a - b)",
    ),
    (
        "sign(-x)",
        |g| {
            let x = v(g, "x");
            let n = g.neg(x);
            g.sign(n)
        },
        "-sign(x)",
    ),
    // Pythagoras
    (
        "cos^2 + sin^2",
        |g| {
            let x = v(g, "x");
            let (c, s) = (g.cos(x), g.sin(x));
            let (c2, s2) = (g.pow(c, 2), g.pow(s, 2));
            g.add2(c2, s2)
        },
        "1",
    ),
    (
        "k cos^2 + k sin^2 + y",
        |g| {
            let (x, y, k) = (v(g, "x"), v(g, "y"), v(g, "k"));
            let (c, s) = (g.cos(x), g.sin(x));
            let (c2, s2) = (g.pow(c, 2), g.pow(s, 2));
            let a = g.mul(&[k, c2]);
            let b = g.mul(&[k, s2]);
            g.add(&[a, y, b])
        },
        "y + k",
    ),
    (
        "3cos^2 + 3sin^2",
        |g| {
            let x = v(g, "x");
            let (c, s) = (g.cos(x), g.sin(x));
            let (c2, s2) = (g.pow(c, 2), g.pow(s, 2));
            let t = g.int(3);
            let a = g.mul2(t, c2);
            let b = g.mul2(t, s2);
            g.add2(a, b)
        },
        "3",
    ),
    (
        "2cos^2 + 3sin^2 stays",
        |g| {
            let x = v(g, "x");
            let (c, s) = (g.cos(x), g.sin(x));
            let (c2, s2) = (g.pow(c, 2), g.pow(s, 2));
            let (t, h) = (g.int(2), g.int(3));
            let a = g.mul2(t, c2);
            let b = g.mul2(h, s2);
            g.add2(a, b)
        },
        "2*cos(x)^2 + 3*sin(x)^2",
    ),
    // trig of sums
    (
        "expand sin(t1 + t2)",
        |g| {
            let (t1, t2) = (v(g, "t1"), v(g, "t2"));
            let (s1, c1, s2, c2) = (g.sin(t1), g.cos(t1), g.sin(t2), g.cos(t2));
            let _ = (s1, c1, s2, c2);
            let s = g.add2(t1, t2);
            let e = g.sin(s);
            expand_trig(g, e)
        },
        "sin(t1)*cos(t2) + cos(t1)*sin(t2)",
    ),
    (
        "expand cos(t1 + t2)",
        |g| {
            let (t1, t2) = (v(g, "t1"), v(g, "t2"));
            let (s1, c1, s2, c2) = (g.sin(t1), g.cos(t1), g.sin(t2), g.cos(t2));
            let _ = (s1, c1, s2, c2);
            let s = g.add2(t1, t2);
            let e = g.cos(s);
            expand_trig(g, e)
        },
        "cos(t1)*cos(t2) - sin(t1)*sin(t2)",
    ),
    (
        "contract S1C2 + C1S2",
        |g| {
            let (t1, t2) = (v(g, "t1"), v(g, "t2"));
            let (s1, c1, s2, c2) = (g.sin(t1), g.cos(t1), g.sin(t2), g.cos(t2));
            let a = g.mul2(s1, c2);
            let b = g.mul2(c1, s2);
            let e = g.add2(a, b);
            contract_trig(g, e)
        },
        "sin(t1 + t2)",
    ),
    (
        "contract d*(C1C2 - S1S2) + y",
        |g| {
            let (t1, t2, d, y) = (v(g, "t1"), v(g, "t2"), v(g, "d"), v(g, "y"));
            let (s1, c1, s2, c2) = (g.sin(t1), g.cos(t1), g.sin(t2), g.cos(t2));
            let a = g.mul(&[d, c1, c2]);
            let b = g.mul(&[d, s1, s2]);
            let e = g.sub(a, b);
            let e = g.add2(e, y);
            contract_trig(g, e)
        },
        "y + d*cos(t1 + t2)",
    ),
    (
        "contract S1C2 - C1S2",
        |g| {
            let (t1, t2) = (v(g, "t1"), v(g, "t2"));
            let (s1, c1, s2, c2) = (g.sin(t1), g.cos(t1), g.sin(t2), g.cos(t2));
            let a = g.mul2(s1, c2);
            let b = g.mul2(c1, s2);
            let e = g.sub(a, b);
            contract_trig(g, e)
        },
        "sin(t1 - t2)",
    ),
    (
        "contract three angles",
        |g| {
            let (t1, t2, t3) = (v(g, "t1"), v(g, "t2"), v(g, "t3"));
            let a = g.add(&[t1, t2, t3]);
            let e = g.cos(a);
            let x = expand_trig(g, e);
            contract_trig(g, x)
        },
        "cos(t1 + t2 + t3)",
    ),
];

#[test]
fn simplification_table() {
    let mut failures = Vec::new();
    for (name, build, expected) in CASES {
        let mut g = Graph::new();
        let e = build(&mut g);
        let got = g.print(e);
        if got != *expected {
            failures.push(format!("{name}: expected `{expected}`, got `{got}`"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn hash_consing_shares_equal_structure() {
    let mut g = Graph::new();
    let (x, y) = (v(&mut g, "x"), v(&mut g, "y"));
    let a = g.mul2(x, y);
    let b = g.mul2(y, x);
    assert_eq!(a, b);
    let s1 = g.sin(a);
    let s2 = g.sin(b);
    assert_eq!(s1, s2);
    let n = g.len();
    let _ = g.add2(s1, x);
    let _ = g.add2(x, s2);
    assert_eq!(g.len(), n + 1);
}

#[test]
fn op_count_by_hand() {
    // e1 = S1*C2*L + D3*S2 - C1 ; e2 = S1*C2*L*D3 (shares S1*C2*L)... counted by hand
    let mut g = Graph::new();
    let (t1, t2, l, d3) = (v(&mut g, "t1"), v(&mut g, "t2"), v(&mut g, "L"), v(&mut g, "D3"));
    let (s1, c1, s2, c2) = (g.sin(t1), g.cos(t1), g.sin(t2), g.cos(t2));
    let a = g.mul(&[s1, c2, l]); // 2 '*'
    let b = g.mul2(d3, s2); // 1 '*'
    let e1 = g.add2(a, b);
    let e1 = g.sub(e1, c1); // 2 '+', the negation is free
    let half = g.rat(1, 2);
    let e2 = g.mul(&[half, s1, c2, l]); // 3 '*' (its own product)
    let x2 = g.pow(l, -2);
    let e3 = g.mul(&[d3, x2]); // D3/L^2: L^2 is 1 '*', the division 1
    let tree = count_ops_tree(&g, &[e1, e2, e3]);
    assert_eq!(tree, OpCount { add: 2, mul: 2 + 1 + 3 + 2, sin: 3, cos: 3, ..Default::default() });
    // as a DAG sin(t1), cos(t2) are computed once for e1 and e2
    let dag = count_ops(&g, &[e1, e2, e3]);
    assert_eq!(dag, OpCount { add: 2, mul: 8, sin: 2, cos: 2, ..Default::default() });
    let shared = count_ops(&g, &[e1, e1]);
    assert_eq!(shared, OpCount { add: 2, mul: 3, sin: 2, cos: 2, ..Default::default() });
    let twice = count_ops_tree(&g, &[e1, e1]);
    assert_eq!(twice, OpCount { add: 4, mul: 6, sin: 4, cos: 4, ..Default::default() });
    assert_eq!(twice.to_string(), "Number of operations : 4 '+' or '-', 6 '*' or '/'\nFunctions : 4 sin, 4 cos");
    assert_eq!(
        OpCount { add: 12, mul: 34, ..Default::default() }.to_string(),
        "Number of operations : 12 '+' or '-', 34 '*' or '/'"
    );
}

#[test]
fn missing_symbol_is_named() {
    let mut g = Graph::new();
    let (x, y) = (v(&mut g, "x"), v(&mut g, "QP1"));
    let e = g.add2(x, y);
    let sx = g.symbol_by_name("x").unwrap();
    let err = robotc_symbolic::evaluate(&g, &[e], &|s| (s == sx).then_some(1.0)).unwrap_err();
    assert_eq!(err.to_string(), "no value for symbol `QP1`");
    g.set_value(g.symbol_by_name("QP1").unwrap(), Some(2.0));
    assert_eq!(robotc_symbolic::evaluate(&g, &[e], &|s| (s == sx).then_some(1.0)).unwrap(), vec![3.0]);
}

#[test]
fn numbers_stay_exact_then_fall_back_to_floats() {
    use robotc_symbolic::Number;
    assert_eq!(Number::rat(6, -4), Number::Rat(-3, 2));
    assert_eq!(Number::rat(1, 3) + Number::rat(1, 6), Number::rat(1, 2));
    let big = Number::int(i64::MAX) + Number::int(1);
    assert!(matches!(big, Number::Float(_)));
    assert_eq!(big.to_f64(), 9223372036854775808.0);
    assert_eq!(Number::rat(2, 3).powi(-2), Number::rat(9, 4));
    assert!(matches!(Number::int(10).powi(30), Number::Float(_)));
    assert_eq!(Number::rat(1, 0), Number::Float(f64::INFINITY));
    assert_eq!(Number::float(-0.0), Number::ZERO);
    assert_eq!(Number::float(0.5) + Number::float(0.5), Number::ONE);
    let mut g = Graph::new();
    let x = v(&mut g, "x");
    let a = g.float(0.25);
    let b = g.rat(1, 4);
    let s = g.add(&[a, b, x]);
    assert_eq!(g.print(s), "x + 0.5");
    let m = g.int(i64::MAX);
    let p = g.mul(&[m, m, x]);
    assert_eq!(g.print(p), "8.507059173023462e37*x");
}
