//! The process stage over the layers: sections and layers in parallel, then the finishing
//! across layers.

use super::*;

/// The process stage: the toolpaths of every layer of `result` for `process`, in mm
/// (`units_mm` per input unit), heights above the lowest layer bottom. Sections and layers
/// in parallel, each layer's travel order starting at the corner of the part's box. The
/// result is the same for any number of threads.
///
/// With [`ProcessOptions::Contours`] there is no stage: the result has no layers.
///
/// # Errors
/// [`Error::Polygon`] for a non-finite contour point; [`Error::InvalidValue`]
/// for a non-positive `units_mm`.
pub fn toolpaths(
    result: &SliceResult,
    process: &ProcessOptions,
    units_mm: Real,
) -> Result<Toolpaths, Error> {
    let mut out = layer_toolpaths(result, process, units_mm)?;
    // Print quality across layers: paths at the machine's resolution, seams aligned from
    // layer to layer, the skirt and brim on the first layer (one layer after the other:
    // the same for any thread count).
    if let ProcessOptions::Fdm(o) = process {
        crate::process::finish_toolpaths(&mut out, &o.quality, o)?;
    }
    Ok(out)
}

/// [`toolpaths`] as the per-layer stage makes them, before the finishing across layers
/// (simplification, seams, skirt).
pub(crate) fn layer_toolpaths(
    result: &SliceResult,
    process: &ProcessOptions,
    units_mm: Real,
) -> Result<Toolpaths, Error> {
    positive_length(Field::Units, units_mm)?;
    let frame = LayerFrame::from_axis(result.axis);
    let base = result
        .layers
        .iter()
        .map(|l| l.bottom)
        .reduce(Real::min)
        .unwrap_or(0.0);
    let mut out = Toolpaths {
        process: process.process(),
        units_mm,
        base,
        layers: Vec::new(),
        stats: ProcessStats::default(),
    };
    if matches!(process, ProcessOptions::Contours) {
        return Ok(out);
    }
    // A solid's sections: open contours closed across the scan's holes; not a scan seen
    // from one side (mostly open layers: a side is no hole, see --shell).
    let close = !warnings::mostly_open(result.stats.open_layers, result.layers.len());
    let (sections, closings): (Vec<Section>, Vec<Closed>) = result
        .layers
        .par_iter()
        .map(|l| {
            if close {
                Section::of_layer_closed(l, &frame, units_mm)
            } else {
                Section::of_layer(l, &frame, units_mm).map(|s| (s, Closed::default()))
            }
        })
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .unzip();
    let slabs: Vec<Slab> = result
        .layers
        .iter()
        .map(|l| Slab {
            bottom: (l.bottom - base) * units_mm,
            top: (l.top - base) * units_mm,
        })
        .collect();
    let regions: Vec<_> = sections.iter().map(|s| s.region.clone()).collect();
    // Every layer's travel starts at the corner of the part's box (so layers order in
    // parallel, and seams start on the same side layer after layer).
    let corner: Point2 =
        crate::polygon::bounds_of(sections.iter().filter_map(|s| s.region.bounds()).flatten())
            .map_or([0.0, 0.0], |[lo, _]| lo);
    let layers = (0..sections.len())
        .into_par_iter()
        .map(|i| {
            let height = slabs[i].top - slabs[i].bottom;
            let work = match process {
                ProcessOptions::Fdm(o) => {
                    let c = if o.infill >= 1.0 {
                        // Solid everywhere: no skin needed.
                        Cover::Everything
                    } else {
                        cover(&regions, &slabs, i, o.top_thickness, o.bottom_thickness)
                    };
                    crate::process::fdm_layer_with(&sections[i], &c, height, i, o, &o.quality)
                }
                ProcessOptions::Slm(o) => slm_layer(&sections[i], i, o),
                ProcessOptions::Contours => Ok(crate::process::LayerWork::default()),
            }?;
            let (paths, _) = order(work.islands, corner);
            Ok::<_, Error>((work.stats, paths))
        })
        .collect::<Result<Vec<_>, _>>()?;
    for ((((w, paths), slab), layer), closed) in layers
        .into_iter()
        .zip(&slabs)
        .zip(&result.layers)
        .zip(&closings)
    {
        let s = &mut out.stats;
        let hole_area = closed.length * (slab.top - slab.bottom);
        s.holes_closed += closed.rings.len();
        s.bridges += closed.bridges;
        s.bridge_length += closed.length;
        s.hole_area += hole_area;
        s.islands += w.islands;
        s.dropped_features += w.dropped_features;
        s.dropped_area += w.dropped_area;
        s.open_lines += w.open_lines;
        s.skin_area += w.skin_area;
        s.fill_area += w.fill_area;
        s.hatches += w.hatches;
        s.path_length += paths
            .iter()
            .map(crate::process::Toolpath::length)
            .sum::<Real>();
        if paths.is_empty() {
            s.empty_layers += 1;
        }
        out.layers.push(LayerToolpaths {
            index: layer.index,
            bottom: slab.bottom,
            top: slab.top,
            height: slab.top - slab.bottom,
            paths,
            hole_area,
        });
    }
    Ok(out)
}
