//! A tool a new user writes against the job API: load a scan, query its MLS field, slice it
//! along +y, write the contours as JSON and FDM G-code, errors with `?`.
//!
//! `cargo run --release --example tool -- ../shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply out/`
//! (the arguments default to the bunny and the current folder).
use mlsslice::core::{MlsSurface, SurfaceOptions, Vec3, read_cloud};
use mlsslice::{Error, Job, Process};

fn main() -> Result<(), Error> {
    let mut args = std::env::args().skip(1);
    let scan = args.next().unwrap_or_else(|| {
        "../shared/data/real/stanford_bunny/reconstruction/bun_zipper.ply".to_owned()
    });
    let out = std::path::PathBuf::from(args.next().unwrap_or_else(|| ".".to_owned()));

    // The field at a point: projected onto the surface, with its curvature.
    let surface = MlsSurface::new(read_cloud(scan.as_ref())?, &SurfaceOptions::default())?;
    let p = surface.project(surface.positions()[0] + Vec3::splat(1e-4))?;
    let curvature = surface.sample(p.point)?.curvature();
    println!(
        "projected to {:?}, mean curvature {:?}",
        p.point,
        curvature.map(|c| c.mean)
    );

    // The contours along +y, as JSON, from the surface just built.
    let surface = std::sync::Arc::new(surface);
    let contours = Job::from_surface(surface.clone())
        .axis([0.0, 1.0, 0.0])
        .run()?;
    contours.write(out.join("bunny.json"))?;
    println!(
        "{} layers, {} contours",
        contours.layers().len(),
        contours.stats().contours
    );

    // FDM G-code: the scan is in metres, the printer in mm.
    let gcode = Job::from_surface(surface)
        .axis([0.0, 1.0, 0.0])
        .units_mm(1000.0)
        .process(Process::fdm().nozzle(0.4).infill(0.2))
        .run()?;
    gcode.write(out.join("bunny.gcode"))?;
    println!(
        "{}",
        gcode.summary(mlsslice::Format::Gcode, &out.join("bunny.gcode"))
    );
    Ok(())
}
