//! The base inertial parameters by the direct symbolic method (guide 3.5.2.2–3.5.2.3, trees
//! 4.2.3, closed loops 4.5.3): `robotc base`, SYMORO+'s `*.regp` and `*base.par`.
//!
//! # The method
//!
//! The energy functions hi of the standard parameters (3.72)–(3.74) obey linear relations with
//! constant coefficients; a parameter whose hi is constant has no effect (3.69), and one whose
//! hi = Σ tik hik is grouped: KRik = Kik + tik Ki (3.70). The relations used, for j = n … 1,
//! i = a(j):
//!
//! - **theorem 1** (joint j revolute, (3.81), (4.14)): hMj = hi iλ10j, hMZj = hi iλ9j,
//!   hXXj + hYYj = hi iλ1+4j, which group Mj, MZj, YYj (XXRj = XXj − YYj, (3.86), (3.90));
//! - **theorem 2** (joint j prismatic, (3.87)–(3.89)): the inertia of link j goes to link i,
//!   iJRi = iJi + iAj jJj jAi;
//! - a **fixed frame** (σj = 2) carries a link rigidly fixed on link i: all its ten parameters
//!   group on link i by (3.80);
//! - **theorem 3** with the practical rules 2–6 of 3.5.2.3 near the base, where r1 is the first
//!   revolute joint on the path from the base to j and r2 the first revolute joint not parallel
//!   to r1: rule 2 ((3.93)–(3.94): j prismatic, r1 < j < r2, aj ∥ ar1: MZj has no effect, MXj
//!   and MYj group on link i), rule 3 ((3.92), table 3.2: aj not ∥ ar1: one of MXj, MYj, MZj
//!   groups or has no effect), rule 4 (j revolute, r1 ≤ j < r2: XXj, XYj, XZj, YZj have no
//!   effect), rule 5 (the same j with its axis along that of r1 — collinear — and ar1 ∥ g and
//!   every axis before j ∥ ar1: MXj, MYj have no effect), rule 6 (j prismatic before r1: MXj, MYj, MZj have no effect);
//! - **theorem 4**: IAj groups with ZZj when ω3,j ≡ q̇j (jωa(j) has no z component: joint 1
//!   revolute on a fixed base, joint 2 with α2 = ±90°, …), with M1 when joint 1 is prismatic on
//!   a fixed base and its axis is perpendicular to gravity; the same argument extends to a
//!   prismatic joint j before r1 whose axis is perpendicular to gravity and to every axis
//!   before it (a gantry): hIAj = hMj − hMa(j);
//! - **closed loops** (4.50)–(4.52): the cut joint k, between frames k (a(k) = i) and k + B
//!   (a(k + B) = j), is aligned, so hk = hk+B; for a revolute cut, hj jλ10k+B = hi iλ10k,
//!   hj jλ9k+B = hi iλ9k, hj jλ1+4k+B = hi iλ1+4k; for a prismatic cut the six inertia columns. Each
//!   relation groups, as 4.5.1 says, the parameter of largest index (3.71) of the link of
//!   largest index that the tree relations did not group.
//!
//! - **parallelograms** (4.53)–(4.56), and parallel links of closed loops in general: links
//!   whose relative orientation is constant on the closed configurations share their angular
//!   velocity, and the inertia of the one of larger index groups on the other; joints whose
//!   variables differ by a constant share their rotor term hIA.
//!
//! Rules 2–6 and theorem 4 assume the base at rest; with a moving base only the general
//! relations apply. The numeric method ([`super::base_numeric`]) catches what the relations
//! leave, as 4.5.1 recommends; `robotc base --numeric` reports it.
//!
//! The relations are kept in reduced form (Gauss–Jordan): each grouped parameter p has
//! hp = Σ tpq hq over the parameters q that stay, so KRq = Kq + Σp tpq Kp.
//!
//! The λ columns are computed from a(j)Tj = [A P] rather than read from table 3.1: a unit
//! parameter of link j, expressed about Oi in frame i (3.80), contributes
//! iJ = A jJ Aᵀ + M (PᵀP I − P Pᵀ) + 2 Pᵀ(A MS) I − P (A MS)ᵀ − (A MS) Pᵀ, iMS = A MS + M P,
//! iM = M; iλ1+4 is I − a aᵀ with a = A z, iλ9 and iλ10 use a and P only: all three free of
//! θj, which is why they are constant for a revolute joint (3.83)–(3.85), (4.11)–(4.13).

use std::collections::{BTreeMap, HashMap};

use robotc_ir::{FrameRole, Robot, Sigma};
use robotc_symbolic::{ExprId, Graph, Node};

use super::energy::base_at_rest;
use super::parameters::{Kind, Parameter};
use crate::geometric::{self, Mat4};
use crate::kinematic::velocities::{BaseMotion, Level, Vec3, link_motion};
use crate::lower::{SymbolMap, lower_expr};

/// Why a parameter has no effect or is grouped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// Theorem 1 (3.86), (3.90), (4.14): Mj, MZj, YYj of a revolute joint.
    Theorem1,
    /// Theorem 2 (3.88)–(3.91): the inertia of a prismatic link.
    Theorem2,
    /// A link on a fixed frame (σ = 2) groups on its antecedent (3.80).
    FixedFrame,
    /// Rule 2 (3.93)–(3.94).
    Rule2,
    /// Rule 3 (3.92), table 3.2.
    Rule3,
    /// Rule 4: XX, XY, XZ, YZ of a revolute link parallel to r1, before r2.
    Rule4,
    /// Rule 5: MX, MY of such a link when the axes before it are parallel to gravity.
    Rule5,
    /// Rule 6: MX, MY, MZ of a prismatic link before r1.
    Rule6,
    /// Theorem 4: IAj with ZZj (or M1).
    Theorem4,
    /// The relations of a cut joint (4.50)–(4.52).
    Loop,
    /// Parallel links of a closed loop, as in a parallelogram (4.53)–(4.56).
    Parallelogram,
}

impl Rule {
    /// The guide's reference.
    pub fn describe(self) -> &'static str {
        match self {
            Rule::Theorem1 => "theorem 1 (3.90)",
            Rule::Theorem2 => "theorem 2 (3.91)",
            Rule::FixedFrame => "fixed frame (3.80)",
            Rule::Rule2 => "rule 2 (3.94)",
            Rule::Rule3 => "rule 3 (3.92), table 3.2",
            Rule::Rule4 => "rule 4 (3.5.2.3)",
            Rule::Rule5 => "rule 5 (3.5.2.3)",
            Rule::Rule6 => "rule 6 (3.5.2.3)",
            Rule::Theorem4 => "theorem 4",
            Rule::Loop => "loop relation (4.51)-(4.52)",
            Rule::Parallelogram => "parallel links (4.55)-(4.56)",
        }
    }
}

/// One base parameter.
#[derive(Clone, Debug)]
pub struct BaseParameter {
    /// The standard parameter that stays.
    pub param: Parameter,
    /// Its name: `XXR6` when parameters are grouped on it (SYMORO+'s R), else `XY2`.
    pub name: String,
    /// KRq = Kq + Σ tpq Kp over the standard parameters' names (`XX6`, …): the regrouping
    /// relation of `*.regp`.
    pub relation: ExprId,
    /// The same with the description's values of the standard parameters (numbers where the
    /// description gives them).
    pub value: ExprId,
    /// Σ tpq Kp, the part grouped on the parameter (0 when none is).
    pub grouped: ExprId,
}

impl BaseParameter {
    /// `XXR6 = XX6 - YY6`: the relation as `*.regp` writes it, the parameter first.
    pub fn relation_text(&self, g: &Graph) -> String {
        let rest = g.display(self.grouped).to_string();
        match rest.strip_prefix('-') {
            Some(r) => format!("{} = {} - {}", self.name, self.param.name(), r.trim_start()),
            None => format!("{} = {} + {rest}", self.name, self.param.name()),
        }
    }
}

/// The result of the symbolic method.
#[derive(Clone, Debug)]
pub struct BaseParameters {
    /// The graph every expression lives in.
    pub graph: Graph,
    /// The base parameters, in the order of the standard ones.
    pub base: Vec<BaseParameter>,
    /// The parameters with no effect, and the rule that says so.
    pub no_effect: Vec<(Parameter, Rule)>,
    /// The grouped parameters: `(p, rule, [(q, tpq)])`, hp = Σ tpq hq over base q.
    pub grouped: Vec<(Parameter, Rule, Form)>,
    /// The parameters of massless virtual links that no rule touched and nothing is grouped
    /// on: independent, but 0, so not base parameters.
    pub zero: Vec<Parameter>,
}

impl BaseParameters {
    /// The standard parameters left as they are (no rule touched them, none grouped on them).
    pub fn is_base(&self, p: Parameter) -> bool {
        self.base.iter().any(|b| b.param == p)
    }

    /// `*.regp`: the regrouping relations, `XXR6 = XX6 - YY6`, one a line, then the
    /// parameters with no effect.
    pub fn regp(&self) -> String {
        let mut s = String::new();
        for b in &self.base {
            if b.name != b.param.name() {
                s.push_str(&b.relation_text(&self.graph));
                s.push('\n');
            }
        }
        s
    }
}

/// A linear relation Σ c h ≡ constant between energy functions, or the terms Σ t hq of a
/// grouped parameter: `(parameter, coefficient)` pairs.
pub type Form = Vec<(Parameter, ExprId)>;

/// The relations in reduced form.
struct Relations {
    /// p → hp = Σ t hq (q not grouped); empty: no effect.
    pivots: BTreeMap<Parameter, (Rule, Form)>,
}

fn is_zero(g: &Graph, e: ExprId) -> bool {
    g.as_num(e).is_some_and(|n| n.is_zero())
}

/// Σ over equal parameters, zero terms dropped.
fn merge(g: &mut Graph, terms: Form) -> Form {
    let mut by: BTreeMap<Parameter, Vec<ExprId>> = BTreeMap::new();
    for (p, c) in terms {
        by.entry(p).or_default().push(c);
    }
    by.into_iter()
        .filter_map(|(p, cs)| {
            let c = g.add(&cs);
            (!is_zero(g, c)).then_some((p, c))
        })
        .collect()
}

impl Relations {
    /// The form with every grouped parameter replaced by its relation.
    fn reduce(&self, g: &mut Graph, form: Form) -> Form {
        let mut out = Vec::new();
        for (q, c) in form {
            match self.pivots.get(&q) {
                Some((_, terms)) => {
                    for &(r, t) in terms {
                        out.push((r, g.mul2(c, t)));
                    }
                }
                None => out.push((q, c)),
            }
        }
        merge(g, out)
    }

    /// Adds Σ c h ≡ const: groups `preferred` if it is still in the reduced form, else the
    /// parameter of largest (link, (3.71) order) index (4.5.1).
    fn add(&mut self, g: &mut Graph, form: Form, preferred: &[Parameter], rule: Rule) {
        let form = self.reduce(g, form);
        let Some(&(p, cp)) = preferred
            .iter()
            .find_map(|x| form.iter().find(|(q, _)| q == x))
            .or_else(|| form.iter().max_by_key(|(q, _)| (q.frame, q.kind)))
        else {
            return;
        };
        // hp = −(1/cp) Σ_{q≠p} cq hq
        let minus_inv = {
            let inv = g.pow(cp, -1);
            g.neg(inv)
        };
        let terms: Form = form.iter().filter(|(q, _)| *q != p).map(|&(q, c)| (q, g.mul2(minus_inv, c))).collect();
        let terms = merge(g, terms);
        let keys: Vec<Parameter> = self.pivots.keys().copied().collect();
        for k in keys {
            let (r, old) = self.pivots.remove(&k).expect("key");
            let mut new = Vec::new();
            for (q, c) in old {
                if q == p {
                    new.extend(terms.iter().map(|&(s, t)| (s, g.mul2(c, t))));
                } else {
                    new.push((q, c));
                }
            }
            let new = merge(g, new);
            self.pivots.insert(k, (r, new));
        }
        self.pivots.insert(p, (rule, terms));
    }
}

fn p(frame: usize, kind: Kind) -> Parameter {
    Parameter { frame, kind }
}

/// The ten components [J11 J12 J13 J22 J23 J33 MSx MSy MSz M] of a unit parameter of link j
/// about Oi in frame i: `j_i` the inertia part A jJ Aᵀ (given), `ms` jMS, `mass` M.
fn about_antecedent(g: &mut Graph, t: &Mat4, j_i: [[ExprId; 3]; 3], ms: Vec3, mass: ExprId) -> [ExprId; 10] {
    let a = |r: usize, c: usize| t.m[r][c];
    let pos: Vec3 = [t.m[0][3], t.m[1][3], t.m[2][3]];
    // MS' = A MS
    let msp: Vec3 = std::array::from_fn(|r| {
        let ts: Vec<ExprId> = (0..3).map(|c| g.mul2(a(r, c), ms[c])).collect();
        g.add(&ts)
    });
    let pp: Vec<ExprId> = (0..3).map(|k| g.mul2(pos[k], pos[k])).collect();
    let p2 = g.add(&pp);
    let pm: Vec<ExprId> = (0..3).map(|k| g.mul2(pos[k], msp[k])).collect();
    let pms = g.add(&pm);
    let two = g.int(2);
    let two_pms = g.mul2(two, pms);
    let entry = |g: &mut Graph, r: usize, c: usize| {
        let mut ts = vec![j_i[r][c]];
        // M (PᵀP δ − Pr Pc)
        let ppc = g.mul2(pos[r], pos[c]);
        let mut geo = vec![g.neg(ppc)];
        if r == c {
            geo.push(p2);
        }
        let geo = g.add(&geo);
        ts.push(g.mul2(mass, geo));
        // 2 PᵀMS' δ − Pr MS'c − MS'r Pc
        if r == c {
            ts.push(two_pms);
        }
        let x = g.mul2(pos[r], msp[c]);
        let y = g.mul2(msp[r], pos[c]);
        ts.push(g.neg(x));
        ts.push(g.neg(y));
        g.add(&ts)
    };
    let mut out = [g.int(0); 10];
    for (k, (r, c)) in [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)].into_iter().enumerate() {
        out[k] = entry(g, r, c);
    }
    for k in 0..3 {
        let mp = g.mul2(mass, pos[k]);
        out[6 + k] = g.add2(msp[k], mp);
    }
    out[9] = mass;
    out
}

/// A jJ Aᵀ for the unit inertia parameter `k` (0 … 5: XX … ZZ).
fn rotated_unit_inertia(g: &mut Graph, t: &Mat4, k: usize) -> [[ExprId; 3]; 3] {
    let (r0, c0) = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)][k];
    // E = e_r0 e_c0ᵀ + e_c0 e_r0ᵀ (once on the diagonal)
    std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            let mut ts = vec![g.mul2(t.m[r][r0], t.m[c][c0])];
            if r0 != c0 {
                ts.push(g.mul2(t.m[r][c0], t.m[c][r0]));
            }
            g.add(&ts)
        })
    })
}

/// iλ10, iλ9 and iλ1+4 of a revolute frame (3.83)–(3.85), (4.11)–(4.13): a unit mass at Oj, a
/// unit MZ (MS' = a), and the inertia I − a aᵀ of XX + YY; free of θj.
fn revolute_columns(g: &mut Graph, t: &Mat4) -> [[ExprId; 10]; 3] {
    let (zero, one) = (g.int(0), g.int(1));
    let a = z_axis(t);
    let mut axis_at_origin = Mat4::identity(g);
    for (r, &ar) in a.iter().enumerate() {
        axis_at_origin.m[r][2] = ar;
        axis_at_origin.m[r][3] = t.m[r][3];
    }
    let l10 = about_antecedent(g, t, [[zero; 3]; 3], [zero; 3], one);
    let l9 = about_antecedent(g, &axis_at_origin, [[zero; 3]; 3], [zero, zero, one], zero);
    let j_i: [[ExprId; 3]; 3] = std::array::from_fn(|r| {
        std::array::from_fn(|c| {
            let aa = g.mul2(a[r], a[c]);
            let naa = g.neg(aa);
            if r == c { g.add2(one, naa) } else { naa }
        })
    });
    let l14 = about_antecedent(g, &axis_at_origin, j_i, [zero; 3], zero);
    [l10, l9, l14]
}

/// iλ1 … iλ6 of a prismatic frame (3.87): the unit inertia parameters rotated, A E Aᵀ.
fn prismatic_columns(g: &mut Graph, t: &Mat4) -> Vec<[ExprId; 10]> {
    let zero = g.int(0);
    (0..6)
        .map(|k| {
            let j_i = rotated_unit_inertia(g, t, k);
            about_antecedent(g, t, j_i, [zero; 3], zero)
        })
        .collect()
}

/// The form h_{kind, j} − Σ λ[m] h_{m, i} (the h of link 0 are constant and dropped).
fn grouping_form(g: &mut Graph, own: Form, i: usize, column: [ExprId; 10]) -> Form {
    let mut form = own;
    if i != 0 {
        for (m, kind) in Kind::INERTIAL.into_iter().enumerate() {
            let c = g.neg(column[m]);
            form.push((p(i, kind), c));
        }
    }
    form
}

/// The cross product of two axes is identically 0.
fn parallel(g: &mut Graph, a: &Vec3, b: &Vec3) -> bool {
    let c = crate::kinematic::velocities::cross(g, a, b);
    c.iter().all(|&e| is_zero(g, e))
}

fn z_axis(t: &Mat4) -> Vec3 {
    [t.m[0][2], t.m[1][2], t.m[2][2]]
}

/// The base parameters of `robot` by the symbolic method (module docs).
pub fn base_parameters(robot: &Robot) -> BaseParameters {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let g = &mut g;
    let at_rest = base_at_rest(robot);
    let tree: Vec<&robotc_ir::Frame> =
        robot.frames.iter().filter(|f| f.role == FrameRole::Tree && f.j >= 1 && f.j <= robot.links.len()).collect();
    // a(j)Tj and 0Tj
    let mut local: BTreeMap<usize, Mat4> = BTreeMap::new();
    let mut absolute: BTreeMap<usize, Mat4> = BTreeMap::from([(0, Mat4::identity(g))]);
    for f in &tree {
        let t = geometric::transform(robot, g, f.j as geometric::FrameId);
        let a = absolute.get(&f.ant).copied().unwrap_or_else(|| Mat4::identity(g));
        let abs = a.mul(g, &t);
        local.insert(f.j, t);
        absolute.insert(f.j, abs);
    }
    let gravity: Vec3 = std::array::from_fn(|k| lower_expr(g, &robot.gravity[k], &symbols));
    let motion = {
        let base = BaseMotion::fixed(g);
        link_motion(robot, g, &symbols, &base, Level::Velocities)
    };
    let mut rel = Relations { pivots: BTreeMap::new() };
    for f in tree.iter().rev() {
        let j = f.j;
        let i = f.ant;
        let t = local[&j];
        // the path from the base to j, base side first (j included)
        let mut path: Vec<usize> = robot.path_to_base(j).into_iter().filter(|&k| k != 0).collect();
        path.reverse();
        let sigma = |k: usize| robot.frame(k).map(|f| f.sigma).unwrap_or(Sigma::Fixed);
        let r1 = path.iter().copied().find(|&k| sigma(k) == Sigma::Revolute);
        let axis = |k: usize| z_axis(&absolute[&k]);
        let r2 = r1.and_then(|r1| {
            let a1 = axis(r1);
            path.iter().copied().find(|&k| {
                sigma(k) == Sigma::Revolute && {
                    let ak = axis(k);
                    !parallel(g, &a1, &ak)
                }
            })
        });
        // j lies after r1 and no later than the last joint before r2
        let before_r2 =
            |k: usize| r2.is_none_or(|r2| path.iter().position(|&x| x == k) < path.iter().position(|&x| x == r2));
        match sigma(j) {
            Sigma::Revolute => {
                // rules 4 and 5 first: they concern j's own parameters
                if let Some(r1) = r1.filter(|_| at_rest && before_r2(j)) {
                    for kind in [Kind::XX, Kind::XY, Kind::XZ, Kind::YZ] {
                        let one = g.int(1);
                        rel.add(g, vec![(p(j, kind), one)], &[p(j, kind)], Rule::Rule4);
                    }
                    let a1 = axis(r1);
                    let along_a1 = |g: &mut Graph, k: usize| {
                        let ak = axis(k);
                        parallel(g, &ak, &a1)
                    };
                    // Oj on the axis of r1: (0Pj − 0Pr1) × ar1 ≡ 0 ("aj along ar1")
                    let collinear = {
                        let (pj, pr) = (absolute[&j], absolute[&r1]);
                        let d: Vec3 = std::array::from_fn(|k| g.sub(pj.m[k][3], pr.m[k][3]));
                        parallel(g, &d, &a1)
                    };
                    let all_vertical = collinear
                        && parallel(g, &a1, &gravity)
                        && path.iter().take_while(|&&k| k != j).all(|&k| along_a1(g, k));
                    if all_vertical {
                        for kind in [Kind::MX, Kind::MY] {
                            let one = g.int(1);
                            rel.add(g, vec![(p(j, kind), one)], &[p(j, kind)], Rule::Rule5);
                        }
                    }
                }
                // theorem 1: hMj = hi iλ10j, hMZj = hi iλ9j, hXXj + hYYj = hi iλ1+4j (3.81)
                let one = g.int(1);
                let [l10, l9, l14] = revolute_columns(g, &t);
                let form = grouping_form(g, vec![(p(j, Kind::M), one)], i, l10);
                rel.add(g, form, &[p(j, Kind::M)], Rule::Theorem1);
                let form = grouping_form(g, vec![(p(j, Kind::MZ), one)], i, l9);
                rel.add(g, form, &[p(j, Kind::MZ)], Rule::Theorem1);
                let own = vec![(p(j, Kind::YY), one), (p(j, Kind::XX), one)];
                let form = grouping_form(g, own, i, l14);
                rel.add(g, form, &[p(j, Kind::YY)], Rule::Theorem1);
            }
            Sigma::Prismatic => {
                let one = g.int(1);
                if at_rest {
                    match r1 {
                        None => {
                            // rule 6
                            for kind in [Kind::MX, Kind::MY, Kind::MZ] {
                                rel.add(g, vec![(p(j, kind), one)], &[p(j, kind)], Rule::Rule6);
                            }
                        }
                        Some(r1) if before_r2(j) => near_base_prismatic(g, robot, &mut rel, j, i, r1, &t, &absolute),
                        Some(_) => {}
                    }
                }
                // theorem 2 (3.87)
                for (k, column) in prismatic_columns(g, &t).into_iter().enumerate() {
                    let kind = Kind::INERTIAL[k];
                    let form = grouping_form(g, vec![(p(j, kind), one)], i, column);
                    rel.add(g, form, &[p(j, kind)], Rule::Theorem2);
                }
            }
            Sigma::Fixed => {
                let zero = g.int(0);
                let one = g.int(1);
                for (k, kind) in Kind::INERTIAL.into_iter().enumerate() {
                    let column = match k {
                        0..6 => {
                            let j_i = rotated_unit_inertia(g, &t, k);
                            about_antecedent(g, &t, j_i, [zero; 3], zero)
                        }
                        6..9 => {
                            let mut ms = [zero; 3];
                            ms[k - 6] = one;
                            about_antecedent(g, &t, [[zero; 3]; 3], ms, zero)
                        }
                        _ => about_antecedent(g, &t, [[zero; 3]; 3], [zero; 3], one),
                    };
                    let form = grouping_form(g, vec![(p(j, kind), one)], i, column);
                    rel.add(g, form, &[p(j, kind)], Rule::FixedFrame);
                }
            }
        }
        // theorem 4
        if at_rest && f.joint.is_some() {
            let one = g.int(1);
            let m1 = g.int(-1);
            let fm = motion.get(j).expect("tree frame");
            match sigma(j) {
                Sigma::Revolute if is_zero(g, fm.w_ant[2]) => {
                    rel.add(g, vec![(p(j, Kind::IA), one), (p(j, Kind::ZZ), m1)], &[p(j, Kind::IA)], Rule::Theorem4);
                }
                // a prismatic joint before r1 (no rotation on the way): hMj − hMa(j) = ½ q̇j² when aj
                // is perpendicular to gravity and to every axis before it (for j = 1: theorem 4)
                Sigma::Prismatic if r1.is_none() => {
                    let a = axis(j);
                    let dot = |g: &mut Graph, b: &Vec3| {
                        let ts: Vec<ExprId> = (0..3).map(|k| g.mul2(a[k], b[k])).collect();
                        g.add(&ts)
                    };
                    let ga = dot(g, &gravity);
                    let orthogonal = is_zero(g, ga)
                        && path.iter().take_while(|&&k| k != j).all(|&k| {
                            let ak = axis(k);
                            let d = dot(g, &ak);
                            is_zero(g, d)
                        });
                    if orthogonal {
                        let mut form = vec![(p(j, Kind::IA), one), (p(j, Kind::M), m1)];
                        if i != 0 {
                            form.push((p(i, Kind::M), one));
                        }
                        rel.add(g, form, &[p(j, Kind::IA)], Rule::Theorem4);
                    }
                }
                _ => {}
            }
        }
    }
    loop_relations(robot, g, &mut rel);
    if !robot.loops.is_empty() {
        parallel_link_relations(robot, g, &absolute, &mut rel);
    }
    finish(robot, g.clone(), &symbols, rel)
}

/// Rules 2 and 3 for a prismatic joint j between r1 and r2.
#[allow(clippy::too_many_arguments)]
fn near_base_prismatic(
    g: &mut Graph,
    robot: &Robot,
    rel: &mut Relations,
    j: usize,
    i: usize,
    r1: usize,
    t: &Mat4,
    absolute: &BTreeMap<usize, Mat4>,
) {
    let one = g.int(1);
    // ar1 in frame j: the third row of r1Aj, jA0 0ar1
    let a_r1 = z_axis(&absolute[&r1]);
    let aj = &absolute[&j];
    let in_j: Vec3 = std::array::from_fn(|c| {
        let ts: Vec<ExprId> = (0..3).map(|r| g.mul2(aj.m[r][c], a_r1[r])).collect();
        g.add(&ts)
    });
    let constant = |g: &Graph, e: ExprId| !depends_on_joints(g, robot, e);
    if !in_j.iter().all(|&e| constant(g, e)) {
        return;
    }
    let [ax, ay, az] = in_j;
    if is_zero(g, ax) && is_zero(g, ay) {
        // rule 2: aj ∥ ar1 (3.93)–(3.94): MZj has no effect; MXj, MYj group on link i
        rel.add(g, vec![(p(j, Kind::MZ), one)], &[p(j, Kind::MZ)], Rule::Rule2);
        let zero = g.int(0);
        for (k, kind) in [(0, Kind::MX), (1, Kind::MY)] {
            let mut ms = [zero; 3];
            ms[k] = one;
            let column = about_antecedent(g, t, [[zero; 3]; 3], ms, zero);
            // only the first moments and ZZ of link i (ωi is along ar1)
            let mut form = vec![(p(j, kind), one)];
            if i != 0 {
                for (m, kk) in [(5, Kind::ZZ), (6, Kind::MX), (7, Kind::MY), (8, Kind::MZ)] {
                    let c = g.neg(column[m]);
                    form.push((p(i, kk), c));
                }
            }
            if form.iter().all(|&(_, c)| constant(g, c)) {
                rel.add(g, form, &[p(j, kind)], Rule::Rule2);
            }
        }
    } else {
        // rule 3 (3.92): jax hMX + jay hMY + jaz hMZ ≡ const
        let form = vec![(p(j, Kind::MX), ax), (p(j, Kind::MY), ay), (p(j, Kind::MZ), az)];
        let form = merge(g, form);
        rel.add(g, form, &[p(j, Kind::MZ), p(j, Kind::MY), p(j, Kind::MX)], Rule::Rule3);
    }
}

/// Whether `e` contains a joint position, velocity or acceleration.
fn depends_on_joints(g: &Graph, robot: &Robot, e: ExprId) -> bool {
    let names: std::collections::HashSet<&str> = robot
        .frames
        .iter()
        .filter_map(|f| f.joint.as_ref())
        .flat_map(|v| [v.q.as_str(), v.qp.as_str(), v.qdp.as_str()])
        .collect();
    let mut stack = vec![e];
    let mut seen = std::collections::HashSet::new();
    while let Some(x) = stack.pop() {
        if !seen.insert(x) {
            continue;
        }
        match g.node(x) {
            Node::Sym(s) => {
                if names.contains(g.symbol_info(*s).name.as_str()) {
                    return true;
                }
            }
            Node::Num(_) | Node::Pi => {}
            Node::Add(ts) | Node::Mul(ts) => stack.extend(ts.iter().copied()),
            Node::Pow(b, _) => stack.push(*b),
            Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) | Node::Sign(a) => stack.push(*a),
            Node::Atan2(a, b) => stack.extend([*a, *b]),
        }
    }
    false
}

/// The relations (4.50)–(4.52) of every cut joint.
fn loop_relations(robot: &Robot, g: &mut Graph, rel: &mut Relations) {
    for l in robot.loops.iter().filter(|l| l.cut_elements.is_empty()) {
        let k = l.cut;
        let (Some(cut), Some(closure)) = (robot.frame(k), robot.frame(l.closure)) else { continue };
        let (i, j) = (cut.ant, closure.ant);
        let tk = geometric::transform(robot, g, k as geometric::FrameId);
        let tb = geometric::transform(robot, g, closure.j as geometric::FrameId);
        let columns = |g: &mut Graph, t: &Mat4| -> Vec<[ExprId; 10]> {
            match cut.sigma {
                Sigma::Revolute => revolute_columns(g, t).to_vec(),
                Sigma::Prismatic => prismatic_columns(g, t),
                Sigma::Fixed => Vec::new(),
            }
        };
        let ci = columns(g, &tk);
        let cj = columns(g, &tb);
        for (a, b) in ci.iter().zip(&cj) {
            // hj jλ(k+B) − hi iλ(k) ≡ 0
            let mut form = Vec::new();
            for (m, kind) in Kind::INERTIAL.into_iter().enumerate() {
                if j != 0 && j <= robot.links.len() {
                    form.push((p(j, kind), b[m]));
                }
                if i != 0 && i <= robot.links.len() {
                    form.push((p(i, kind), g.neg(a[m])));
                }
            }
            let form = merge(g, form);
            if form.iter().all(|&(_, c)| !depends_on_joints(g, robot, c)) {
                rel.add(g, form, &[], Rule::Loop);
            }
        }
    }
}

/// A few closed configurations of the loops in one assembly mode (the explicit solution's,
/// where there is one): the first from random values, the next ones from small steps of the
/// active joints, so that the loops stay in the same mode. Unknown constants take
/// [`generic_value`](crate::loops::generic_value), as the closure solver does.
fn closed_samples(robot: &Robot, count: usize) -> Vec<HashMap<String, f64>> {
    use crate::loops;
    let sys = loops::LoopSystem::new(robot, &HashMap::new());
    let explicit = loops::explicit_solution(robot);
    let mut rng = loops::Rng::new(0x0B45_E5EE_D000_0001);
    let Some(x) = sys.random_closed(&mut rng) else { return Vec::new() };
    let mut out = Vec::new();
    for _ in 0..4 * count {
        if out.len() == count {
            break;
        }
        let mut active = HashMap::new();
        let mut start = HashMap::new();
        for (v, &q) in sys.vars.iter().zip(&x) {
            if v.kind == loops::VarKind::Active {
                active.insert(v.name.clone(), q + rng.sym(0.3));
            } else {
                start.insert(v.name.clone(), q);
            }
        }
        for (var, e) in &explicit {
            let lookup = |s: &str| active.get(s).or(start.get(s)).copied().or_else(|| Some(loops::generic_value(s)));
            if let Some(v) = e.eval(&lookup) {
                start.insert(var.clone(), v);
            }
        }
        if let Ok(closed) = loops::close_loops(robot, &active, &start) {
            out.push(closed);
        }
    }
    out
}

/// A number within 1e-9 of p/q, q ≤ 12, as that exact rational; `None` otherwise.
fn exact(g: &mut Graph, x: f64) -> Option<ExprId> {
    (1..=12).find_map(|q| {
        let p = (x * q as f64).round();
        ((x - p / q as f64).abs() < 1e-9).then(|| g.rat(p as i64, q))
    })
}

/// Parallelogram loops (4.53)–(4.56), and parallel links of closed loops in general: two links
/// a < b whose relative orientation aAb is constant on the closed configurations have the same
/// angular velocity (4.54), so the inertia of b groups on a, aJRa = aJa + aAb bJb bAa (4.55),
/// (4.56); two joints whose variables differ by a constant (qb ∓ qa) have hIAb = hIAa. The
/// orientation is found numerically on closed configurations and kept only when its entries
/// are exact small rationals (signed permutations, the parallelogram's case); the numerical
/// method checks the rest.
fn parallel_link_relations(robot: &Robot, g: &mut Graph, absolute: &BTreeMap<usize, Mat4>, rel: &mut Relations) {
    let samples = closed_samples(robot, 3);
    if samples.len() < 3 {
        return;
    }
    // the links of each loop: the two branches from the root to i and to j (pairs are taken
    // inside one loop, where the relative orientation depends on the loop's variables only)
    let branch = |from: usize, root: usize| -> Vec<usize> {
        robot.path_to_base(from).into_iter().take_while(|&k| k != root).filter(|k| absolute.contains_key(k)).collect()
    };
    let loop_links: Vec<Vec<usize>> = robot
        .loops
        .iter()
        .map(|l| {
            let mut v = branch(l.i, l.root);
            v.extend(branch(l.j, l.root));
            if l.root >= 1 {
                v.push(l.root);
            }
            v.sort_unstable();
            v.dedup();
            v
        })
        .collect();
    let frames: Vec<usize> = absolute.keys().copied().filter(|&j| j >= 1).collect();
    let joint_names: Vec<(usize, String)> =
        robot.frames.iter().filter_map(|f| Some((f.j, f.joint.as_ref()?.q.clone()))).collect();
    let value = |g: &Graph, sample: &HashMap<String, f64>, e: ExprId| -> Option<f64> {
        robotc_symbolic::evaluate(g, &[e], &|s| {
            let name = &g.symbol_info(s).name;
            sample.get(name).copied().or(g.symbol_info(s).value).or_else(|| {
                // a joint outside the loops: any value (it moves both links alike or neither)
                Some(if joint_names.iter().any(|(_, q)| q == name) { 0.3 } else { crate::loops::generic_value(name) })
            })
        })
        .ok()
        .map(|v| v[0])
    };
    // 0Aj of every frame at every sample
    let rotations: Vec<BTreeMap<usize, [[f64; 3]; 3]>> = samples
        .iter()
        .map(|sample| {
            frames
                .iter()
                .filter_map(|&j| {
                    let t = &absolute[&j];
                    let mut m = [[0.0; 3]; 3];
                    for (r, row) in m.iter_mut().enumerate() {
                        for (c, x) in row.iter_mut().enumerate() {
                            *x = value(g, sample, t.m[r][c])?;
                        }
                    }
                    Some((j, m))
                })
                .collect()
        })
        .collect();
    let relative = |s: usize, a: usize, b: usize| -> Option<[[f64; 3]; 3]> {
        let (ra, rb) = (rotations[s].get(&a)?, rotations[s].get(&b)?);
        Some(std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|k| ra[k][r] * rb[k][c]).sum())))
    };
    let one = g.int(1);
    for (ib, &b) in frames.iter().enumerate() {
        for &a in &frames[..ib] {
            if !loop_links.iter().any(|l| l.contains(&a) && l.contains(&b)) {
                continue;
            }
            let Some(r0) = relative(0, a, b) else { continue };
            let constant = (1..samples.len()).all(|s| {
                relative(s, a, b).is_some_and(|r| (0..3).all(|x| (0..3).all(|y| (r[x][y] - r0[x][y]).abs() < 1e-9)))
            });
            if !constant {
                continue;
            }
            // the constant rotation, exactly
            let Some(entries) = (0..9).map(|k| exact(g, r0[k / 3][k % 3])).collect::<Option<Vec<_>>>() else {
                continue;
            };
            let mut t = Mat4::identity(g);
            for (k, &e) in entries.iter().enumerate() {
                t.m[k / 3][k % 3] = e;
            }
            for k in 0..6 {
                let j_a = rotated_unit_inertia(g, &t, k);
                // only the inertia part: the links share ω, not their origins' velocities
                let mut form = vec![(p(b, Kind::INERTIAL[k]), one)];
                for (m, kind) in Kind::INERTIAL[..6].iter().enumerate() {
                    let (r, c) = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)][m];
                    let x = g.neg(j_a[r][c]);
                    form.push((p(a, *kind), x));
                }
                rel.add(g, form, &[p(b, Kind::INERTIAL[k])], Rule::Parallelogram);
            }
        }
    }
    // joints whose variables differ by a constant: hIAb = hIAa
    let qs: Vec<(usize, &String)> = joint_names
        .iter()
        .filter(|(j, _)| robot.frame(*j).is_some_and(|f| f.role == FrameRole::Tree))
        .map(|(j, q)| (*j, q))
        .collect();
    for (ib, &(b, qb)) in qs.iter().enumerate() {
        for &(a, qa) in &qs[..ib] {
            for sign in [1.0, -1.0] {
                let d: Option<Vec<f64>> = samples.iter().map(|s| Some(s.get(qb)? - sign * s.get(qa)?)).collect();
                let Some(d) = d else { continue };
                let wrap = |x: f64| {
                    (x - d[0] + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
                };
                if d.iter().all(|&x| wrap(x).abs() < 1e-9) {
                    let m1 = g.int(-1);
                    rel.add(
                        g,
                        vec![(p(b, Kind::IA), one), (p(a, Kind::IA), m1)],
                        &[p(b, Kind::IA)],
                        Rule::Parallelogram,
                    );
                }
            }
        }
    }
}

/// The base parameters from the reduced relations.
fn finish(robot: &Robot, mut g: Graph, symbols: &SymbolMap, rel: Relations) -> BaseParameters {
    let mut all: Vec<Parameter> = Vec::new();
    for f in robot.frames.iter().filter(|f| f.role == FrameRole::Tree && f.j >= 1 && f.j <= robot.links.len()) {
        all.extend(Kind::INERTIAL.iter().map(|&kind| p(f.j, kind)));
        if f.joint.is_some() {
            all.push(p(f.j, Kind::IA));
        }
    }
    let g = &mut g;
    let named = |g: &mut Graph, q: Parameter| {
        let s = g.symbol(&q.name(), robotc_symbolic::SymbolKind::CONSTANT);
        g.sym(s)
    };
    let valued = |g: &mut Graph, q: Parameter| {
        let l = &robot.links[q.frame - 1];
        if l.massless { g.int(0) } else { lower_expr(g, q.expr(robot), symbols) }
    };
    let mut no_effect = Vec::new();
    let mut grouped = Vec::new();
    let mut contributions: BTreeMap<Parameter, Vec<(Parameter, ExprId)>> = BTreeMap::new();
    for (&q, (rule, terms)) in &rel.pivots {
        if terms.is_empty() {
            no_effect.push((q, *rule));
        } else {
            grouped.push((q, *rule, terms.clone()));
            for &(b, t) in terms {
                contributions.entry(b).or_default().push((q, t));
            }
        }
    }
    let mut base = Vec::new();
    let mut zero = Vec::new();
    for q in all {
        if rel.pivots.contains_key(&q) {
            continue;
        }
        let contrib = contributions.get(&q).cloned().unwrap_or_default();
        let mut rs = Vec::new();
        let mut vs = vec![valued(g, q)];
        for &(k, t) in &contrib {
            let nk = named(g, k);
            rs.push(g.mul2(t, nk));
            let vk = valued(g, k);
            vs.push(g.mul2(t, vk));
        }
        let grouped = g.add(&rs);
        let own = named(g, q);
        let relation = g.add2(own, grouped);
        let value = g.add(&vs);
        // a parameter of a massless link that nothing is grouped on is 0, not a parameter
        if robot.links[q.frame - 1].massless && contrib.is_empty() {
            zero.push(q);
            continue;
        }
        let name = if contrib.is_empty() { q.name() } else { format!("{}R{}", q.kind.name(), q.frame) };
        base.push(BaseParameter { param: q, name, relation, value, grouped });
    }
    BaseParameters { graph: g.clone(), base, no_effect, grouped, zero }
}

/// The robot with its base parameters in place of the standard ones (SYMORO+'s
/// `*base.par`): the grouped parameters and those with no effect are 0, a regrouped parameter
/// is its value when the description's values make it a number, the general symbol `XXR6`
/// otherwise, and the others stay as written. Every dynamic model of
/// this robot gives the same torques with fewer operations (`--base`).
pub fn base_robot(robot: &Robot, base: &BaseParameters) -> Robot {
    use robotc_ir::{Expr, Number};
    let mut out = robot.clone();
    let set = |out: &mut Robot, q: Parameter, e: Expr| {
        let l = &mut out.links[q.frame - 1];
        match q.kind {
            Kind::XX | Kind::XY | Kind::XZ | Kind::YY | Kind::YZ | Kind::ZZ => l.inertia[q.kind.column()] = e,
            Kind::MX | Kind::MY | Kind::MZ => l.ms[q.kind.column() - 6] = e,
            Kind::M => l.mass = e,
            Kind::IA => l.ia = e,
            Kind::FV => l.fv = e,
            Kind::FS => l.fs = e,
        }
    };
    for (q, _) in &base.no_effect {
        set(&mut out, *q, Expr::zero());
    }
    for (q, _, _) in &base.grouped {
        set(&mut out, *q, Expr::zero());
    }
    let g = &base.graph;
    for b in base.base.iter().filter(|b| b.name != b.param.name()) {
        let value = robotc_symbolic::evaluate(g, &[b.value], &|s| g.symbol_info(s).value).ok().map(|v| v[0]);
        // a number stays a number (constants fold in the models); otherwise the symbol
        let e = match value {
            Some(v) => Expr::num(Number::Float(v)),
            None => Expr::sym(&b.name),
        };
        set(&mut out, b.param, e);
        out.links[b.param.frame - 1].massless = false;
    }
    out
}
