//! The process stage over the layers: sections and layers in parallel, then the finishing
//! across layers.

use super::*;
use crate::polygon::Region;
use crate::process::{Bridge, FdmOptions, LayerSupport};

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
    let fdm = match process {
        ProcessOptions::Fdm(o) => Some(o),
        _ => None,
    };
    let across = match fdm {
        Some(o) => overhangs_and_supports(&regions, &slabs, o)?,
        None => Across::default(),
    };
    let layers = (0..sections.len())
        .into_par_iter()
        .map(|i| {
            let height = slabs[i].top - slabs[i].bottom;
            let mut work = match process {
                ProcessOptions::Fdm(o) => {
                    let c = if o.infill >= 1.0 {
                        // Solid everywhere: no skin needed.
                        Cover::Everything
                    } else {
                        cover(&regions, &slabs, i, o.top_thickness, o.bottom_thickness)
                    };
                    let bridges = across.bridges.get(i).map_or(&[][..], Vec::as_slice);
                    crate::process::fdm_layer_bridged(
                        &sections[i],
                        &c,
                        height,
                        i,
                        o,
                        &o.quality,
                        bridges,
                    )
                }
                ProcessOptions::Slm(o) => slm_layer(&sections[i], i, o),
                ProcessOptions::Contours => Ok(crate::process::LayerWork::default()),
            }?;
            if let (Some(o), Some(s)) = (fdm, across.supports.get(i)) {
                work.islands.extend(crate::process::support_islands(
                    s,
                    height,
                    o.line_width,
                    &o.support,
                )?);
            }
            let (paths, _) = order(work.islands, corner);
            Ok::<_, Error>((work.stats, paths))
        })
        .collect::<Result<Vec<_>, _>>()?;
    for (i, ((((w, paths), slab), layer), closed)) in layers
        .into_iter()
        .zip(&slabs)
        .zip(&result.layers)
        .zip(&closings)
        .enumerate()
    {
        let s = &mut out.stats;
        let hole_area = closed.length * (slab.top - slab.bottom);
        s.holes_closed += closed.rings.len();
        s.hole_bridges += closed.bridges;
        s.hole_bridge_length += closed.length;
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
        let height = slab.top - slab.bottom;
        for p in paths.iter().filter(|p| p.role.is_support()) {
            let len = p.length();
            s.support_length += len;
            s.support_volume += len * crate::process::cross_section(p.width, height);
        }
        let overhang = across.overhangs.get(i).cloned().unwrap_or_default();
        out.layers.push(LayerToolpaths {
            index: layer.index,
            bottom: slab.bottom,
            top: slab.top,
            height,
            paths,
            hole_area,
            overhang: overhang.rings().map(<[_]>::to_vec).collect(),
        });
    }
    let s = &mut out.stats;
    s.overhang_area = across.overhangs.iter().map(Region::area).sum();
    s.overhang_layers = across.overhangs.iter().filter(|o| !o.is_empty()).count();
    s.supported_area = across.supported_area;
    s.bridged_area = across.bridged_area;
    s.bridges = across.bridges.iter().map(Vec::len).sum();
    s.support_area = across.supports.iter().map(|l| l.support.area()).sum();
    Ok(out)
}

/// What the layers' neighbours make of each layer (issue 30): its overhang, its bridges,
/// its support; empty without FDM.
#[derive(Debug, Default)]
struct Across {
    overhangs: Vec<Region>,
    bridges: Vec<Vec<Bridge>>,
    supports: Vec<LayerSupport>,
    supported_area: Real,
    bridged_area: Real,
}

/// Every layer's overhang and its bridges (in parallel); with supports on, the supports
/// (top-down, one layer after the other). The same for any thread count.
fn overhangs_and_supports(
    regions: &[Region],
    slabs: &[Slab],
    o: &FdmOptions,
) -> Result<Across, Error> {
    let so = &o.support;
    let reach = |i: usize| so.reach(slabs[i].top - slabs[i].bottom, o.line_width);
    let overhangs: Vec<Region> = (0..regions.len())
        .into_par_iter()
        .map(|i| {
            let below = i.checked_sub(1).and_then(|k| regions.get(k));
            crate::process::overhang(below, &regions[i], reach(i))
        })
        .collect::<Result<_, _>>()?;
    let bridges: Vec<Vec<Bridge>> = (0..regions.len())
        .into_par_iter()
        .map(|i| match i.checked_sub(1).and_then(|k| regions.get(k)) {
            Some(below) => {
                crate::process::find_bridges(&overhangs[i], below, reach(i), o.line_width)
            }
            None => Ok(Vec::new()),
        })
        .collect::<Result<_, _>>()?;
    let bridged_area = overhangs
        .par_iter()
        .zip(&bridges)
        .map(|(over, b)| {
            if b.is_empty() {
                0.0
            } else {
                over.intersection(&Region::union_all(b.iter().map(|b| &b.overhang)))
                    .area()
            }
        })
        .collect::<Vec<Real>>()
        .iter()
        .sum();
    // Bridges print whether or not supports are asked for: a span held on both sides
    // needs none.
    if !so.mode.is_on() {
        return Ok(Across {
            overhangs,
            bridges,
            bridged_area,
            ..Across::default()
        });
    }
    // What each layer asks to be supported: near its overhang, over air, less its bridges.
    let needs: Vec<Region> = (0..regions.len())
        .into_par_iter()
        .map(|i| {
            let (over, b) = (&overhangs[i], &bridges[i]);
            let Some(below) = i.checked_sub(1).and_then(|k| regions.get(k)) else {
                return Ok(Region::empty());
            };
            let need = crate::process::support_need(over, &regions[i], below, reach(i))?;
            Ok(if b.is_empty() {
                need
            } else {
                let bridged = Region::union_all(b.iter().map(|b| &b.area));
                need.difference(&bridged)
            })
        })
        .collect::<Result<_, crate::polygon::PolygonError>>()?;
    // The part grown by the xy gap, at the support's resolution (a scan's walls have a
    // point every few hundredths of a mm; the gap is a few tenths).
    let keep_out: Vec<Region> = regions
        .par_iter()
        .map(|r| {
            crate::process::coarse(&r.offset(
                so.xy_gap + crate::process::SUPPORT_RESOLUTION,
                crate::process::JOIN,
            )?)
        })
        .collect::<Result<_, _>>()?;
    let supports = crate::process::plan_supports(&needs, &keep_out, slabs, so, o.line_width)?;
    // The overhang over the support layer under it (bridged parts apart).
    let supported_area = (0..regions.len())
        .into_par_iter()
        .map(|i| {
            let over = &overhangs[i];
            match crate::process::support_top(slabs, i, so.z_gap) {
                Some(j) if !over.is_empty() && !supports[j].support.is_empty() => {
                    let b = &bridges[i];
                    let over = if b.is_empty() {
                        over.clone()
                    } else {
                        over.difference(&Region::union_all(b.iter().map(|b| &b.overhang)))
                    };
                    over.intersection(&supports[j].support).area()
                }
                _ => 0.0,
            }
        })
        .collect::<Vec<Real>>()
        .iter()
        .sum();
    Ok(Across {
        overhangs,
        bridges,
        supports,
        supported_area,
        bridged_area,
    })
}
