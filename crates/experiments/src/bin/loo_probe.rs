//! Throwaway: the leave-one-out error over scales.
#![allow(clippy::print_stdout, missing_docs)]
use mls_core::{MlsSurface, SurfaceOptions};
use mlsslice_experiments::{bunny_conf_path, bunny_path, Nominal, fig11_cases};
fn main() -> anyhow::Result<()> {
    let mut clouds = vec![("bunny".to_string(), mls_core::read_cloud(&bunny_path().unwrap())?), ("scans".to_string(), mls_core::read_cloud(&bunny_conf_path().unwrap())?)];
    let can = Nominal::new(mls_core::synth::RevolvedShape::can());
    for c in fig11_cases() { clouds.push((format!("can {} {:?} {}", c.n, c.sampling, c.sigma), c.cloud(&can))); }
    for (name, cloud) in clouds {
        let s = MlsSurface::new(cloud, &SurfaceOptions::default())?;
        let sp = s.spacing();
        let mut line = format!("{name}: sp {sp:.3e}");
        for f in [1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0] {
            let l = s.leave_one_out(f * sp, 4000);
            line += &format!(" | {f}: rms {:.3} med {:.3} fail {}", l.rms / sp, l.median / sp, l.failed);
        }
        println!("{line}");
    }
    Ok(())
}
