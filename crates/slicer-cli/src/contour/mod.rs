//! Contour tracing on one slice plane: the seed's predictor–corrector march (§5.2) with
//! the corrections of DESIGN.md.
//!
//! - [`trace_slice`]: all contours of one plane, from the surface samples near it.
//! - [`ContourOptions`]: the chord bound δs and the march's limits.
//!
//! Per slice: seeds are surface samples near the plane ([`seed`]); from each seed not yet
//! covered by a traced contour, a point on the section curve is found by a bracketed root
//! of g on a line in the plane, and the curve is followed ([`march`]) with steps from
//! eq. 10, each segment verified against the surface and shortened until its chord error is
//! within δs. A march that leaves the data turns back and traces the other way from its
//! seed; the result is then an open contour. [`assemble`] orients and orders the loops and
//! bridges gaps on request.

mod assemble;
mod march;
mod projection;
mod seed;

pub use march::{ContourOptions, SliceContours, trace_slice, trace_slice_with};
pub use projection::projection_contours;
pub use seed::{Seed, SeedOrder, seeds_near, surface_seeds};

#[cfg(test)]
mod data_edge_tests;
#[cfg(test)]
mod tests;
