//! Reproduces the experiments of the seed paper (Yang & Qian, *Adaptive slicing of moving
//! least squares surfaces*, §6) with this implementation, with plots.
//!
//! Run: `cargo run --release -p mlsslice-experiments --bin reproduce`
//!
//! Writes `docs/RESULTS.md` and its pictures under `docs/results/` (SVG drawn with
//! plotters), from scratch; the page is also printed on stdout. `-- fig8 fig11` runs only
//! the named parts (fig2, fig8, fig9, fig11, fig12, table3) and writes only their pictures
//! and a page of those parts (for development; the committed page is the full run).
//!
//! One module per part of the page: [`fig2`], [`fig8`], [`fig9`], [`fig11`] (with Table 2),
//! [`table3`] (which slices every shape and also draws [`fig12`] from its wine glass), on
//! the shared [`page`], [`plot`], [`section`], [`stats`] and [`can`].

/// The noisy can of the seed's Table 1, as an MLS surface.
mod can;
/// Fig. 11 and Table 2: the noisy can sliced at z = 1.2.
mod fig11;
/// Fig. 12: the wine glass sliced adaptively.
mod fig12;
/// Fig. 2: projection slicing against MLS slicing, on the bunny.
mod fig2;
/// Fig. 8: curvature of horizontal sections of the can.
mod fig8;
/// Fig. 9: slices of the can in top view; adaptive contour spacing.
mod fig9;
/// The Markdown page and its number format.
mod page;
/// Drawing helpers: canvas with footer, ranges, colours.
mod plot;
/// Sections of an MLS surface and their curvature (closed formula and circle fit).
mod section;
/// Summary statistics of measured values.
mod stats;
/// Table 3: every shape sliced adaptively, against uniform stacks.
mod table3;

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::page::Page;

/// The command that regenerates the page, written into the page and every picture.
const CMD: &str = "cargo run --release -p mlsslice-experiments --bin reproduce";

fn docs_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs")
}

fn main() -> anyhow::Result<()> {
    let start = Instant::now();
    let only: Vec<String> = std::env::args().skip(1).collect();
    let want = |name: &str| only.is_empty() || only.iter().any(|o| o == name);
    let docs = docs_dir();
    let dir = docs.join("results");
    if only.is_empty() && dir.exists() {
        std::fs::remove_dir_all(&dir)?;
    }
    std::fs::create_dir_all(&dir)?;
    let mut page = Page::new(dir);
    page.p("# Results: the seed's experiments, reproduced");
    page.p(format!(
        "Generated from scratch by `{CMD}` (crates/experiments/src/bin/reproduce/, helpers in \
         crates/experiments/src/): this page and every picture under \
         `docs/results/`. Every number below is the one that command printed; the run's \
         seconds are on 2 cores (rayon's default pool). The seed is Yang & Qian, *Adaptive \
         slicing of moving least squares surfaces* (`../shared/seed/`); its figure and table \
         numbers are used as section titles. Units are the models' (inches for the synthetic \
         shapes, as in the seed; metres for the bunny). Curvature is signed: negative where \
         convex (a circle of radius ρ seen from outside has −1/ρ). Related measurements: \
         [accuracy.md](accuracy.md) (contours and stacks against exact geometry), \
         [cusp.md](cusp.md) (the layer-thickness formulas), \
         [curvature-baseline.md](curvature-baseline.md)."
    ));
    let mut timings = Vec::new();
    type Part = fn(&mut Page) -> anyhow::Result<()>;
    let parts: [(&str, Part); 6] = [
        ("fig2", fig2::run),
        ("fig8", fig8::run),
        ("fig9", fig9::run),
        ("fig11", fig11::run),
        ("fig12", table3::run),
        ("table3", table3::run),
    ];
    let mut ran_stack = false;
    for (name, part) in parts {
        if !want(name) {
            continue;
        }
        if (name == "fig12" || name == "table3") && ran_stack {
            continue; // one function makes both
        }
        ran_stack |= name == "fig12" || name == "table3";
        let t = Instant::now();
        part(&mut page)?;
        timings.push(format!("{name} {:.1} s", t.elapsed().as_secs_f64()));
        eprintln!(
            "[reproduce] {name} done in {:.1} s",
            t.elapsed().as_secs_f64()
        );
    }
    page.p(format!(
        "_Total run time: {:.1} s ({})._",
        start.elapsed().as_secs_f64(),
        timings.join(", ")
    ));
    std::fs::write(docs.join("RESULTS.md"), &page.md)?;
    Ok(())
}
