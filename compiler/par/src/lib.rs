//! SYMORO+ robot files (`.par`): reading, writing, and translation to `.symo`.
//!
//! A `.par` file (SYMORO+ user guide, 5.4.1) lists a robot's parameters in Khalil–Kleinfinger
//! notation as `key = values` lines. Two dialects exist, and [`read_par`] accepts both:
//!
//! - **SYMORO+** (the Mathematica package): capitalised keys (`Ant`, `Sigma`, `Alpha`, `Theta`,
//!   `R`, …), Mathematica values (`-Pi/2`, `Sin[x]`, `1.5*^-3`), bare lists `a, b, c` continued
//!   over lines, `(* comments *)`, Latin-1 text;
//! - **OpenSYMORO** (the Python successor): lower-case keys, lists in braces `{a, b, c}`, sympy
//!   values (`pi`, `sin(x)`, `x**2`), and the extra keys `is_mobile`, `is_floating`, `eta`, `k`.
//!
//! Values never guess: a malformed number (`0.1.5`, `0x10`, `1e`), two numbers side by side,
//! `--` and a mixed-encoding file are errors with a line and column; a line break between two
//! values separates them, even before a `-`. [`import`] also gives the file's encoding, decided
//! once per file (UTF-8 when valid, else Latin-1 throughout).
//!
//! Keys are matched without regard to case; `GAM` and `Dimension` are ignored. A line
//! `name = value;` (with the `;`, the form of SYMORO+'s `.cons` file) whose name is not a key gives
//! the value of a constant (a parameter), kept in [`ParRobot::constants`]. The values are kept
//! as **value strings** in the `.symo` expression syntax (see [`ParRobot`]).
//!
//! ```
//! let text = "(* Robotname = 'RP' *)\nNL = 2\nNJ = 2\nNF = 2\nType = 0\n\
//!             Ant = 0,1\nSigma = 0,1\nAlpha = 0,-Pi/2\nTheta = t1,0\nR = 0,r2\n";
//! let robot = robotc_par::read_par(text.as_bytes()).unwrap();
//! assert_eq!(robot.alpha, ["0", "-pi/2"]);
//! assert_eq!(robotc_par::read_par(robotc_par::write_par(&robot).as_bytes()).unwrap(), robot);
//! assert!(robotc_par::to_symo(&robot).contains("joint j2 prismatic on j1 { alpha = -pi/2 }"));
//! ```

#![warn(missing_docs)]

mod decode;
mod expr;
mod from_ir;
mod keys;
mod lexer;
mod reader;
mod robot;
mod symo;
mod writer;

pub use decode::Encoding;
pub use from_ir::from_robot;
pub use reader::{Imported, import, read_par};
pub use robot::{DYNAMIC_KEYS, INERTIAL_KEYS, ParError, ParRobot, WRENCH_KEYS};
pub use symo::{to_symo, unit_of};
pub use writer::write_par;
