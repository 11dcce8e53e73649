//! Accuracy tests: contours and layer stacks against exact geometry, with the measurements
//! of the `mlsslice_experiments` library (the full report is the `accuracy` binary's,
//! `docs/accuracy.md`). The tests on the Stanford bunny skip, with a message on stderr,
//! when `../shared/data` is absent.

/// The real bunny: closed contours away from the scan's holes, distance to its mesh.
mod bunny;
/// The seed's Fig. 11 claim: the noisy can's slice within σ of the nominal can.
mod can;
/// The chord error measured independently of the marcher.
mod chord;
/// Excess and deficient containment on exact revolved shapes (issue 12).
mod containment;
/// The bunny's raw range scans: the `.conf` reader's convention, slicing the merged cloud.
mod scans;
/// The sphere's adaptive stack against the exact optimum and the nominal sphere.
mod stack;
