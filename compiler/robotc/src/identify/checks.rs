//! The warnings of `robotc identify` (docs/models/identification.md, "Warnings"): data that do
//! not excite the parameters, and estimates that no physical robot has.

use robotc_ir::physical::{self, PseudoInertiaDefect, show};
use robotc_models::identification::parameters::{Kind, Parameter};

use super::Estimate;

/// Fewer equations than this per identified parameter: a warning. Below it the residual
/// variance σ² = ‖ρ‖² / (r − b), and with it every standard deviation, rests on too few
/// degrees of freedom, and a column is easily dependent on the others by accident.
pub const MIN_EQUATIONS_PER_PARAMETER: usize = 10;

/// The default of `--max-condition`, for the condition number of the weighted observation
/// matrix Ww in SI units. To first order the relative error of the estimates is at most the
/// condition number times the relative error of the torques; exciting trajectories give tens
/// to a few hundreds (71 for the test arm's sums of sines), so 1000 flags only data that
/// clearly do not excite some parameters (the same arm barely moving gives 1e8); see
/// docs/models/identification.md.
pub const DEFAULT_MAX_CONDITION: f64 = 1000.0;

/// What a warning is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WarningKind {
    /// The data do not excite the parameters.
    Excitation,
    /// An estimate, or a link's set of estimates, that no rigid body has.
    Consistency,
}

impl WarningKind {
    pub fn name(self) -> &'static str {
        match self {
            WarningKind::Excitation => "excitation",
            WarningKind::Consistency => "consistency",
        }
    }
}

/// One warning of the report.
#[derive(Clone, Debug, PartialEq)]
pub struct Warning {
    pub kind: WarningKind,
    /// The identified parameters it concerns (none for the excitation as a whole).
    pub parameters: Vec<String>,
    pub message: String,
}

/// The excitation warnings: too few equations per parameter, a condition number above
/// `max_condition`.
pub fn excitation(equations: usize, parameters: usize, condition: f64, max_condition: f64) -> Vec<Warning> {
    let mut out = Vec::new();
    if equations < MIN_EQUATIONS_PER_PARAMETER * parameters {
        out.push(Warning {
            kind: WarningKind::Excitation,
            parameters: Vec::new(),
            message: format!(
                "{equations} equations for {parameters} identified parameters, fewer than \
                 {MIN_EQUATIONS_PER_PARAMETER} per parameter: the estimates and their standard deviations are \
                 unreliable; give more samples"
            ),
        });
    }
    // a NaN condition (a singular matrix) is a warning too
    if condition.is_nan() || condition > max_condition {
        out.push(Warning {
            kind: WarningKind::Excitation,
            parameters: Vec::new(),
            message: format!(
                "the condition number of the weighted observation matrix is {}, above --max-condition {}: the trajectory does not excite the parameters well (some are nearly \
                 dependent); use a richer trajectory (larger and faster motions of every joint)",
                show(condition),
                show(max_condition)
            ),
        });
    }
    out
}

/// What a negative value of a parameter identified alone contradicts.
fn sign_rule(kind: Kind) -> Option<&'static str> {
    match kind {
        Kind::M => Some("a mass is positive or zero"),
        Kind::XX | Kind::YY | Kind::ZZ => Some("a moment of inertia about an axis is positive or zero"),
        Kind::IA => Some("a rotor inertia is positive or zero"),
        Kind::FV | Kind::FS => Some("friction dissipates: its coefficients are positive or zero"),
        _ => None,
    }
}

/// The physical consistency of the estimates that can be judged: a standard parameter
/// identified alone (not regrouped) whose sign is fixed by physics, and a link whose ten
/// inertial parameters are all identified alone (its pseudo-inertia matrix). Regrouped
/// parameters mix several links' and cannot be judged one by one.
pub(super) fn consistency(estimates: &[Estimate]) -> Vec<Warning> {
    let mut out = Vec::new();
    let alone: Vec<(Parameter, &Estimate)> = estimates.iter().filter_map(|e| e.alone.map(|p| (p, e))).collect();
    for (p, e) in &alone {
        if let Some(rule) = sign_rule(p.kind)
            && e.value < 0.0
        {
            out.push(Warning {
                kind: WarningKind::Consistency,
                parameters: vec![e.name.clone()],
                message: format!(
                    "the estimate of {} is negative, {} ± {} ({:.1} standard deviations below 0): {rule}",
                    e.name,
                    show(e.value),
                    show(e.std),
                    -e.value / e.std
                ),
            });
        }
    }
    let mut frames: Vec<usize> = alone.iter().map(|(p, _)| p.frame).collect();
    frames.sort_unstable();
    frames.dedup();
    for frame in frames {
        let value = |kind: Kind| alone.iter().find(|(p, _)| p.frame == frame && p.kind == kind).map(|(_, e)| e.value);
        let inertial =
            [Kind::XX, Kind::XY, Kind::XZ, Kind::YY, Kind::YZ, Kind::ZZ, Kind::MX, Kind::MY, Kind::MZ, Kind::M]
                .map(value);
        let Some(k) = inertial.iter().copied().collect::<Option<Vec<f64>>>() else { continue };
        let inertia = [k[0], k[1], k[2], k[3], k[4], k[5]];
        match physical::pseudo_inertia_defect(&inertia, &[k[6], k[7], k[8]], k[9]) {
            // reported above, as M alone
            None | Some(PseudoInertiaDefect::NegativeMass(_)) => {}
            Some(defect) => out.push(Warning {
                kind: WarningKind::Consistency,
                parameters: ["XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M"]
                    .map(|n| format!("{n}{frame}"))
                    .to_vec(),
                message: format!(
                    "the estimates XX{frame} … M{frame} of link {frame} are physically inconsistent: its pseudo-inertia \
                     matrix is not positive semi-definite: {}",
                    defect.describe()
                ),
            }),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn estimate(kind: Kind, frame: usize, value: f64) -> Estimate {
        let p = Parameter { frame, kind };
        Estimate { name: p.name(), relation: vec![(p.name(), 1.0)], value, std: 0.01, alone: Some(p) }
    }

    /// The ten inertial estimates of link `frame` for J about the origin, MS, M.
    fn link(frame: usize, j: [f64; 6], ms: [f64; 3], m: f64) -> Vec<Estimate> {
        let kinds = [Kind::XX, Kind::XY, Kind::XZ, Kind::YY, Kind::YZ, Kind::ZZ, Kind::MX, Kind::MY, Kind::MZ, Kind::M];
        let values = [j[0], j[1], j[2], j[3], j[4], j[5], ms[0], ms[1], ms[2], m];
        kinds.iter().zip(values).map(|(&k, v)| estimate(k, frame, v)).collect()
    }

    #[test]
    fn excitation_warns_on_few_equations_and_a_large_condition() {
        assert!(excitation(1000, 20, 50.0, 1000.0).is_empty());
        let few = excitation(150, 20, 50.0, 1000.0);
        assert_eq!(few.len(), 1);
        assert!(few[0].message.contains("150 equations for 20"), "{}", few[0].message);
        let ill = excitation(1000, 20, 2e4, 1000.0);
        assert_eq!(ill.len(), 1);
        assert!(ill[0].message.contains("is 20000, above --max-condition 1000"), "{}", ill[0].message);
        assert_eq!(excitation(100, 20, f64::NAN, 1000.0).len(), 2);
    }

    #[test]
    fn consistency_judges_parameters_identified_alone() {
        // a physical link (a box of 2 kg, centre of mass at (0.1, 0, 0.2)), FV1 > 0: no warning
        let (m, s) = (2.0, [0.1, 0.0, 0.2]);
        let j = [0.01 + m * 0.04, 0.0, -m * 0.1 * 0.2, 0.02 + m * 0.05, 0.0, 0.025 + m * 0.01];
        let mut good = link(2, j, s.map(|x| m * x), m);
        good.push(estimate(Kind::FV, 1, 0.5));
        assert_eq!(consistency(&good), Vec::new());
        // a negative friction alone is reported; a regrouped one (not alone) is not judged
        let mut bad = good;
        bad.push(estimate(Kind::FS, 1, -0.3));
        let mut grouped = estimate(Kind::FV, 3, -0.3);
        grouped.alone = None;
        bad.push(grouped);
        let w = consistency(&bad);
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(w[0].parameters, vec!["FS1".to_string()]);
        assert!(w[0].message.contains("30.0 standard deviations below 0"), "{}", w[0].message);
        // a link whose inertia about the centre of mass breaks the triangle inequality
        let broken = link(3, [0.1, 0.0, 0.0, 0.1, 0.0, 0.5], [0.0; 3], 1.0);
        let w = consistency(&broken);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(w[0].message.contains("link 3") && w[0].message.contains("ZZ"), "{}", w[0].message);
        // nine of the ten: the link cannot be judged
        assert_eq!(consistency(&broken[..9]), Vec::new());
        // a negative mass is reported once, as M alone
        let w = consistency(&link(4, [0.1, 0.0, 0.0, 0.1, 0.0, 0.1], [0.0; 3], -1.0));
        assert_eq!(w.len(), 1, "{w:?}");
        assert_eq!(w[0].parameters, vec!["M4".to_string()]);
    }
}
