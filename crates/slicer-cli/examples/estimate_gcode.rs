//! The print-time estimate of any G-code file, as mlsslice writes it into its own
//! (`;TIME:`): Marlin's trapezoid planner with junction deviation.
//!
//! ```text
//! cargo run --release -p mls-slicer --example estimate_gcode -- FILE.gcode [ACCEL] [JD]
//! ```
//!
//! Run on another slicer's file, it checks the estimator against that slicer's own
//! (`docs/process.md`).

use mls_slicer::{QualityOptions, estimate_gcode};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: estimate_gcode FILE.gcode [ACCELERATION mm/s²] [JUNCTION DEVIATION mm]")?;
    let acceleration = match args.next() {
        Some(a) => a.parse()?,
        None => QualityOptions::DEFAULT_ACCELERATION,
    };
    let jd = match args.next() {
        Some(j) => j.parse()?,
        None => QualityOptions::DEFAULT_JUNCTION_DEVIATION,
    };
    let text = std::fs::read_to_string(&path)?;
    let e = estimate_gcode(&text, acceleration, jd);
    println!("{path}: {e:?}");
    Ok(())
}
