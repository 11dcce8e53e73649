//! One SLM layer: the beam-compensated contours of every island and the hatches inside
//! them, and its open contours as single lines.

use super::compensation::{Section, compensate};
use super::fdm::LayerWork;
use super::hatches::hatches;
use super::limits::SlmOptions;
use super::toolpath::{PathRole, ProcessStats, Toolpath};
use crate::polygon::PolygonError;

/// The SLM paths of layer `index` of `section`: hatch angle `hatch_angle + index ×
/// hatch_rotation`.
///
/// # Errors
/// A polygon operation's refusal (non-finite data).
pub fn slm_layer(
    section: &Section,
    index: usize,
    o: &SlmOptions,
) -> Result<LayerWork, PolygonError> {
    let width = 2.0 * o.beam_offset;
    let comp = compensate(&section.region, o.beam_offset)?;
    let mut stats = ProcessStats {
        islands: section.region.polygons().len(),
        dropped_features: comp.dropped,
        dropped_area: comp.dropped_area,
        open_lines: section.open.len(),
        ..ProcessStats::default()
    };
    #[expect(clippy::cast_precision_loss, reason = "layer indices are small")]
    let angle = (o.hatch_angle + index as f64 * o.hatch_rotation).to_radians();
    let mut islands = Vec::with_capacity(comp.islands.len() + section.open.len());
    for island in &comp.islands {
        let contours: Vec<Toolpath> = island
            .compensated
            .rings()
            .map(|ring| Toolpath {
                role: PathRole::Contour,
                closed: true,
                width,
                points: ring.to_vec(),
                travel: Vec::new(),
            })
            .collect();
        let segments = hatches(&island.compensated, angle, o.hatch_spacing, o.stripe_width)?;
        stats.hatches += segments.len();
        stats.fill_area += island.compensated.area();
        let hatch_paths = segments
            .into_iter()
            .map(|[a, b]| Toolpath {
                role: PathRole::Hatch,
                closed: false,
                width: o.hatch_spacing,
                points: vec![a, b],
                travel: Vec::new(),
            })
            .collect();
        islands.push(vec![contours, hatch_paths]);
    }
    for line in &section.open {
        islands.push(vec![vec![Toolpath {
            role: PathRole::OpenLine,
            closed: false,
            width,
            points: line.clone(),
            travel: Vec::new(),
        }]]);
    }
    Ok(LayerWork { islands, stats })
}
