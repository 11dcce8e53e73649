//! Building one layer: its sections (cached by height), its containment outline, its
//! walls measured against the surface.

use super::*;

/// The most share of the nearest section's area a deficient layer's end section may hold
/// and still be taken for the face itself (empty, or specks where the MLS face is not
/// quite plane): only then is it traced again (`LayerTracer::retrace_end_faces`). A layer
/// near a pole has its bottom section's area about half its top's.
pub(crate) const FACE_SPECKS: Real = 0.01;

/// The least share of the nearest section's area an end section of a deficient layer must
/// hold (`LayerTracer::retrace_end_faces`): a flat face's edge holds nearly all of it
/// (the can's cap, 0.8 of the radius 0.88 one layer up: 0.82), a pole's section a
/// vanishing share.
pub(crate) const FLAT_FACE_AREA: Real = 0.5;

/// The deepest a deficient layer's end section is traced again inside the layer, as a
/// share of its thickness (`LayerTracer::retrace_end_faces`): a rounded end's section
/// grows like the height from it (a pole) or its square root (a torus's bottom), so there
/// it holds at most a twentieth (a fifth) of the area one layer up, never
/// [`FLAT_FACE_AREA`] of it.
pub(crate) const END_FACE_DEPTH: Real = 0.05;

/// Where a deficient layer's end section is the part's flat bottom or top face, the
/// shares of the cusp inside the layer's end (at most [`END_FACE_DEPTH`]) at which the
/// section is traced again (`LayerTracer::retrace_end_faces`). The nearer the face the
/// better: where the face meets a rounded edge, the wall below the section's height
/// stands outside the part by about that height; the MLS face is plane only to its own
/// error, so farther shares follow.
pub(crate) const END_FACE_SHARES: [Real; 3] = [1e-3, 1e-2, 1e-1];

/// The area the closed contours enclose on the layer plane, holes taken away.
pub(crate) fn closed_area(frame: LayerFrame, contours: &[Contour]) -> Real {
    contours
        .iter()
        .filter(|c| c.closed)
        .map(|c| {
            let ring: Vec<Point2> = c.points.iter().map(|&p| frame.to_layer(p)).collect();
            let area = signed_area(&ring).abs();
            if c.hole { -area } else { area }
        })
        .sum()
}

/// What one layer needs to trace its contours, shared by all layers.
pub(crate) struct LayerTracer<'a> {
    pub surface: &'a MlsSurface,
    pub frame: LayerFrame,
    pub(crate) seeds: &'a SeedOrder<'a>,
    pub(crate) seed_band: Real,
    pub(crate) contour: &'a ContourOptions,
    pub(crate) field: Option<&'a CurvatureField>,
    pub method: Method,
    pub(crate) sorted_points: &'a [Vec3],
    /// The containment asked for, and the planner that gives each layer's section heights.
    pub(crate) containment: Containment,
    pub(crate) planner: &'a Planner,
    /// The sections a containment outline has traced, by height (see [`SectionCache`]).
    pub(crate) sections: SectionCache,
}

/// Sections traced for containment outlines, by the bits of their height: adjacent layers
/// share the section at their common boundary, and a restack's trial layers from one bottom
/// share the bottom's (the bunny under excess traced most sections two to four times). A
/// section is a pure function of its height, so what the cache returns is what a trace
/// would, whichever thread filled it. At most [`SectionCache::CAPACITY`] sections are kept
/// (later ones are traced every time).
#[derive(Default)]
pub(crate) struct SectionCache {
    traced: std::sync::Mutex<std::collections::HashMap<u64, (Vec<Contour>, Real)>>,
}

impl SectionCache {
    /// Most sections kept: a few per layer of a large plan (each a few kB of contours).
    const CAPACITY: usize = 1 << 14;

    /// The section at `height`, from the cache or from `trace` (and then kept).
    pub(crate) fn get_or_trace(
        &self,
        height: Real,
        trace: impl FnOnce() -> (Vec<Contour>, Real),
    ) -> (Vec<Contour>, Real) {
        let key = height.to_bits();
        // (A poisoned lock only means another thread panicked while holding it; the map
        // holds whole entries either way.)
        let lock = || {
            self.traced
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
        };
        if let Some(hit) = lock().get(&key) {
            return hit.clone();
        }
        let traced = trace();
        let mut map = lock();
        if map.len() < Self::CAPACITY {
            map.entry(key).or_insert_with(|| traced.clone());
        }
        traced
    }
}

/// One layer as built: its plan, its contours and, once measured, its deviation.
#[derive(Debug, Clone)]
pub(crate) struct Built {
    pub planned: PlannedLayer,
    pub diagnostics: LayerDiagnostics,
    pub contours: Vec<Contour>,
    pub chord_error: Real,
    pub measured: Option<MeasuredDeviation>,
    /// A containment outline's contours lifted onto their sections (what its walls are
    /// measured from); `None` for a plain slice contour.
    pub lifted: Option<Vec<Contour>>,
    /// Open contours the containment outline could not take in.
    pub uncontained: usize,
    /// A containment outline's sections (height, contours), kept so that one more can be
    /// added ([`LayerTracer::refine_contained`]); empty for a plain slice contour.
    pub sections: Vec<(Real, Vec<Contour>)>,
}

impl Built {
    pub(crate) fn new(
        planned: PlannedLayer,
        diagnostics: LayerDiagnostics,
        contours: Vec<Contour>,
        chord_error: Real,
    ) -> Self {
        Self {
            planned,
            diagnostics,
            contours,
            chord_error,
            measured: None,
            lifted: None,
            uncontained: 0,
            sections: Vec::new(),
        }
    }
}

impl LayerTracer<'_> {
    /// The contours of one planned layer (not measured yet).
    pub fn build(&self, planned: PlannedLayer, diagnostics: LayerDiagnostics) -> Built {
        let height = planned.slice_height;
        let (contours, chord_error) = match self.method {
            Method::Mls if self.containment != Containment::Mid => {
                return self.build_contained(planned, diagnostics);
            }
            Method::Mls => self.trace(height),
            Method::Projection { band } => {
                let link = 3.0 * self.surface.spacing().max(band);
                (
                    projection_contours(self.sorted_points, self.frame, height, band, link),
                    0.0,
                )
            }
        };
        Built::new(planned, diagnostics, contours, chord_error)
    }

    /// The MLS section at `height`: its contours and largest chord error.
    fn trace(&self, height: Real) -> (Vec<Contour>, Real) {
        let near = self.seeds.near(height, self.seed_band);
        let out = trace_slice_with(
            self.surface,
            self.frame,
            height,
            &near,
            self.contour,
            self.field,
        );
        (out.contours, out.max_chord_error)
    }

    /// The MLS section at `height` for a containment outline, traced once
    /// ([`SectionCache`]).
    fn section(&self, height: Real) -> (Vec<Contour>, Real) {
        self.sections.get_or_trace(height, || self.trace(height))
    }

    /// A layer holding the part's flat bottom or top face: the section at its end plane
    /// (the face itself) is empty, or specks where the MLS face is not quite plane, but the
    /// part over the layer is bounded by the section just inside it (the sections over the
    /// open layer meet there). Under deficient the empty one would leave the layer empty
    /// (the bottle of docs/plans.md lost its first and last layers so). Such an end section
    /// of `sections`, holding less than [`FACE_SPECKS`] of the area of the nearest other
    /// section, is traced again at [`END_FACE_SHARES`] of the cusp inside the layer, and
    /// the first that holds [`FLAT_FACE_AREA`] of that area replaces it. A rounded end (a
    /// pole, a torus's bottom) has sections that shrink to nothing towards it and keeps its
    /// own (see [`END_FACE_DEPTH`]). Where the face meets a rounded edge the wall below the
    /// new height stands outside the part by about that height, which the measurement finds
    /// and reports.
    fn retrace_end_faces(
        &self,
        planned: &PlannedLayer,
        sections: &mut [(Real, Vec<Contour>)],
        chord_error: &mut Real,
    ) {
        let area = |contours: &[Contour]| closed_area(self.frame, contours);
        let same_height = |a: Real, b: Real| (a - b).abs() <= 1e-12 * (1.0 + b.abs());
        let cusp = self.planner.options().cusp;
        let mut areas: Vec<Real> = sections.iter().map(|(_, c)| area(c)).collect();
        for k in 0..sections.len() {
            let height = sections[k].0;
            let inwards = if same_height(height, planned.bottom) {
                1.0
            } else if same_height(height, planned.top) {
                -1.0
            } else {
                continue;
            };
            // The nearest other section with an area: what the face's edge should hold.
            let Some(expected) = sections
                .iter()
                .zip(&areas)
                .filter(|((h, _), a)| !same_height(*h, height) && **a > 0.0)
                .min_by(|a, b| (a.0.0 - height).abs().total_cmp(&(b.0.0 - height).abs()))
                .map(|(_, a)| *a)
            else {
                return;
            };
            if areas[k] >= FACE_SPECKS * expected {
                continue;
            }
            for share in END_FACE_SHARES {
                let step = (share * cusp).min(END_FACE_DEPTH * planned.thickness());
                let inside = height + inwards * step;
                let (retraced, chord) = self.section(inside);
                let retraced_area = area(&retraced);
                if retraced_area >= FLAT_FACE_AREA * expected {
                    *chord_error = chord_error.max(chord);
                    sections[k] = (inside, retraced);
                    areas[k] = retraced_area;
                    break;
                }
            }
        }
    }

    /// A layer under excess or deficient containment: the union or intersection of its
    /// sections at the planner's section heights (the cut's reused), see
    /// [`crate::containment`]; the cut contour alone where the booleans refuse it.
    fn build_contained(&self, planned: PlannedLayer, diagnostics: LayerDiagnostics) -> Built {
        let cut = planned.slice_height;
        let same = |h: Real| (h - cut).abs() <= 1e-12 * (1.0 + cut.abs());
        let mut heights = vec![cut];
        heights.extend(
            self.planner
                .section_heights(&planned)
                .into_iter()
                .filter(|h| !same(*h)),
        );
        // The sections are independent traces: in parallel (a restack's trial layers are
        // built one after another, so this is where their second core comes from), in
        // order, so the outline does not depend on the threads.
        let traced: Vec<(Real, (Vec<Contour>, Real))> = heights
            .into_par_iter()
            .with_max_len(1) // each section its own task
            .map(|h| (h, self.section(h)))
            .collect();
        let mut chord_error: Real = 0.0;
        let mut sections = Vec::with_capacity(traced.len());
        for (h, (contours, chord)) in traced {
            chord_error = chord_error.max(chord);
            sections.push((h, contours));
        }
        // A flat bottom or top face's empty end section would leave a deficient layer empty.
        if self.containment == Containment::Deficient {
            self.retrace_end_faces(&planned, &mut sections, &mut chord_error);
        }
        self.combine(planned, diagnostics, sections, chord_error)
    }

    /// The layer's outline from its `sections` (the cut's first), see
    /// [`Self::build_contained`].
    fn combine(
        &self,
        planned: PlannedLayer,
        diagnostics: LayerDiagnostics,
        sections: Vec<(Real, Vec<Contour>)>,
        chord_error: Real,
    ) -> Built {
        let cut = planned.slice_height;
        match contain(
            self.surface,
            self.frame,
            self.containment,
            cut,
            &sections,
            self.contour.chord,
        ) {
            Some(c) => {
                let mut b = Built::new(planned, diagnostics, c.contours, chord_error);
                b.lifted = Some(c.lifted);
                b.uncontained = c.uncontained;
                b.sections = sections;
                b
            }
            None => {
                let contours = sections.into_iter().next().map(|s| s.1).unwrap_or_default();
                let uncontained = contours.len();
                let mut b = Built::new(planned, diagnostics, contours, chord_error);
                b.uncontained = uncontained;
                b
            }
        }
    }

    /// The contained layer `b` with one more section, at `height` (inside the layer): where
    /// the measurement found its walls on the wrong side, the surface bulges past the
    /// sections it has (an extremum the planning samples did not predict: a scan's
    /// ripples). `None` for mid, a layer without sections, or a height outside it or at
    /// one of its sections already.
    pub(crate) fn refine_contained(&self, b: &Built, height: Real) -> Option<Built> {
        let (bottom, top) = (b.planned.bottom, b.planned.top);
        let apart = 1e-9 * (top - bottom);
        let inside = height > bottom + apart && height < top - apart;
        if self.containment == Containment::Mid
            || b.sections.is_empty()
            || !inside
            || b.sections.iter().any(|(h, _)| (h - height).abs() <= apart)
        {
            return None;
        }
        let (contours, chord) = self.section(height);
        let mut sections = b.sections.clone();
        sections.push((height, contours));
        Some(self.combine(b.planned, b.diagnostics, sections, b.chord_error.max(chord)))
    }
}
