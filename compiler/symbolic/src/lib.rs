//! The symbolic engine of robotc: expressions, simplification, evaluation, operation counts and
//! the optimizer that turns model equations into a listing of assignments. It knows nothing of
//! robots.
//!
//! # Invariants
//!
//! - **Hash-consing.** Every node lives in a [`Graph`] and is interned by its content: equal
//!   structure ⇒ equal [`ExprId`]. Comparing ids is comparing expressions.
//! - **Topological ids.** A node's children always have smaller ids than the node; ascending id
//!   order is a topological order (evaluation, counting and the optimizer rely on it).
//! - **Canonical, simplified construction.** The constructors ([`Graph::add`], [`Graph::mul`],
//!   [`Graph::pow`], [`Graph::sin`], …) always return the canonical simplified form; nothing
//!   else creates nodes. The form:
//!   - constants are exact rationals ([`Number::Rat`], `i64/i64`) folded as built, with an `f64`
//!     fallback on overflow; π is the atom [`Node::Pi`], exact multiples are `Mul([r, Pi])`;
//!   - **negation is multiplication by −1**: `−x` is `Mul([-1, x])`, `−(c·m)` negates the
//!     coefficient, and a coefficient times a single sum is distributed (`−(a + b) = −a − b`),
//!     so `a − a = 0` and `−(−x) = x` hold by construction;
//!   - `Mul`: the numeric coefficient first when ≠ 1, then ≥ 1 factors (never sums of one
//!     factor with a coefficient, never nested products, never constants), each base once with
//!     its integer exponent (`x·x = x²`, `x²/x = x`), sorted by the id of the base;
//!   - `Add`: ≥ 2 terms, never nested, each monomial once with its collected coefficient
//!     (`2x + 3x = 5x`), sorted by the id of the monomial, the constant last when ≠ 0;
//!     `k·cos²u·m + k·sin²u·m` becomes `k·m`;
//!   - a sum that is a factor of a product or the base of a power is **primitive**: its
//!     rational content (common factor and sign of the first term) moves to the coefficient,
//!     so `(−a − b)·z = −z·(a + b)` and `(2a + 2b)² = 4·(a + b)²` whichever way they are built;
//!   - `Pow(x, k)` has `k ∉ {0, 1}` and `x` neither constant, product nor power;
//!     `sqrt(r)^k` of a rational `r ≥ 0` is exact (`sqrt(2)² = 2`);
//!   - `sin`/`cos` are exact at multiples of π/6 and π/4 (`sin(π/4) = 1/2·sqrt(2)`), shift
//!     `u + kπ/2` to `±sin u`/`±cos u`, and take out the sign of a negative-form argument
//!     (`sin(−x) = −sin x`, `cos(−x) = cos x`) — see [`Graph::is_negative_form`];
//!   - `sqrt` of a rational square is exact; `sign` and `atan2` of constants fold; `sin`,
//!     `cos` of float constants fold, of other rationals stay exact (`sin(1/2)`).
//!
//!   The form does not depend on how an expression was written (`(x + y) + z` and
//!   `x + (y + z)` are one node; a property test checks it) as long as constants are exact:
//!   float arithmetic (the fallback on overflow, `atan2` of constants, division by zero giving
//!   ±∞) does not associate, so expressions with float constants may have several forms.
//!   The order of terms and factors follows node ids, so it depends on construction order
//!   (deterministic for a deterministic caller).
//! - **Memoised evaluation.** [`evaluate`] computes each reachable node once.
//! - **Counting.** [`count_ops`] counts each DAG node once; [`count_ops_tree`] counts the
//!   outputs as independent trees; `count_ops ≤ count_ops_tree`.
//!
//! Sums of angles are only rewritten on demand: [`expand_trig`], [`contract_trig`] and
//! [`contract_trig_sum`] (the sum itself only, for models built step by step); multiple
//! angles such as `sin(2x)` are left alone.
//!
//! # Example
//!
//! ```
//! use robotc_symbolic::{Graph, SymbolKind, count_ops, evaluate, optimize, Options};
//!
//! let mut g = Graph::new();
//! let th1 = g.var("th1", SymbolKind::JOINT_VAR);
//! let d3 = g.var("D3", SymbolKind::CONSTANT);
//! let half_pi = g.pi_times(1, 2);
//! let a = g.add2(th1, half_pi);
//! let c = g.cos(a); // cos(th1 + pi/2) = -sin(th1)
//! let e = g.mul2(d3, c);
//! assert_eq!(g.print(e), "-D3*sin(th1)");
//! assert_eq!(count_ops(&g, &[e]).to_string(), "Number of operations : 0 '+' or '-', 1 '*' or '/'\nFunctions : 1 sin");
//!
//! let s = g.symbol_by_name("th1").unwrap();
//! g.set_value(s, Some(0.5));
//! let d = g.symbol_by_name("D3").unwrap();
//! let v = evaluate(&g, &[e], &|x| (x == d).then_some(2.0)).unwrap();
//! assert!((v[0] + 2.0 * 0.5f64.sin()).abs() < 1e-15);
//!
//! let out = optimize(&mut g, &[("P".to_string(), e)], &["*"], Options::default());
//! assert_eq!(out.listing(&g), "P = -D3*sin(th1)\n");
//! ```

#![warn(missing_docs)]

pub mod budget;
mod count;
mod derivative;
mod eval;
pub mod factor;
mod graph;
mod number;
pub mod optimize;
mod print;
pub mod solve;
mod tape;
mod trig;

pub use count::{OpCount, count_ops, count_ops_tree};
pub use derivative::derivative;
pub use eval::{EvalError, evaluate, sign_f64};
pub use factor::{Factored, factor};
pub use graph::{ExprId, Graph, Node, Symbol, SymbolId, SymbolKind};
pub use number::Number;
pub use optimize::{Assignment, Optimized, Options, non_finite_constant, optimize};
pub use print::ExprDisplay;
pub use solve::{LinearSolve, Rhs, SolveMethod, Then};
pub use tape::Tape;
pub use trig::{contract_trig, contract_trig_sum, expand_trig};
