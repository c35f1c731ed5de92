//! The geometric constraint equations of the loops (guide (2.4), 5.5.7, the `cgel` model).
//!
//! For loop number l (1-based, in the order of the spec, the guide's loop b = k − n) with
//! cut joint k and closure frame k+B, the product around the loop k+BTj … iTk (the factors of
//! [`crate::geometric::chain`] from k+B to k, through the root of the loop) equals I4. The
//! outputs are the twelve elements of k+BTk − I4, named `Llrs` (r = 1…3 the row, s = 1…4 the
//! column, as `TiTjrs`; the guide prints no names for this model): `L111 … L134` for the
//! first loop. Each must vanish at every closed configuration.

use robotc_ir::Robot;
use robotc_symbolic::Graph;

use crate::geometric::{FrameId, Mat4, sin_cos_name, transform_between};
use crate::listing::{ModelListing, optimized_listing};
use crate::lower::SymbolMap;
use crate::options::{AngleSums, ModelOptions};

/// k+BTk of loop `index` (0-based): the product around the loop, (2.4).
pub fn loop_product(robot: &Robot, g: &mut Graph, index: usize) -> Mat4 {
    let lp = &robot.loops[index];
    transform_between(robot, g, lp.closure as FrameId, lp.cut as FrameId)
}

/// The name of the (r, s) element (0-based) of the constraint equations of loop `index`
/// (0-based): `L{index+1}{r+1}{s+1}`.
pub fn constraint_name(index: usize, r: usize, s: usize) -> String {
    format!("L{}{}{}", index + 1, r + 1, s + 1)
}

/// The `cgel` model: for every loop the twelve elements of k+BTj … iTk − I4 over the joint
/// variables, through the optimizer (`Sj`, `Cj` for the sines and cosines, `X1, X2, …` for
/// other shared subexpressions). `select` keeps the outputs named exactly or by prefix
/// (`L1*`, `*`).
pub fn constraint_model(robot: &Robot, select: &[&str], options: &ModelOptions) -> ModelListing {
    let (symbols, mut g) = SymbolMap::with_graph(robot);
    let mut outputs = Vec::new();
    for index in 0..robot.loops.len() {
        let mut t = loop_product(robot, &mut g, index);
        if options.angle_sums == AngleSums::Contracted {
            t = t.contracted(&mut g);
        }
        for r in 0..3 {
            for s in 0..4 {
                let mut e = t.m[r][s];
                if r == s {
                    let one = g.int(1);
                    e = g.sub(e, one);
                }
                outputs.push((constraint_name(index, r, s), e));
            }
        }
    }
    let mut hook = |g: &Graph, e| sin_cos_name(g, &symbols, e);
    optimized_listing(g, outputs, select, &mut hook)
}
