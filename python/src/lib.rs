//! The `mlsslice` Python module (`mlsslice._mlsslice`, wrapped by `python/mlsslice/`):
//! `read(path) -> Cloud`, `slice(points, …) -> Slices`, and `Error`, over the library's
//! [`mls_slicer::Job`]. Every keyword of `slice` is a flag of `mlsslice slice` with `_`
//! for `-`, mapped to the job as the binary maps its flags ([`options`]), so the defaults
//! and the bytes written are the binary's. The job runs on a worker thread with the GIL
//! released; the calling thread polls for Ctrl-C and delivers progress ([`run`]).

mod convert;
mod options;
mod run;

use std::path::PathBuf;

use numpy::PyArray2;
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use mls_slicer::{Format, Sliced};

pyo3::create_exception!(
    mlsslice,
    Error,
    PyValueError,
    "A bad setting, bad points or an unusable input. `field` names the keyword \
     argument the error is about (`\"cusp\"`, `\"points\"`), or is None."
);

pyo3::create_exception!(
    mlsslice,
    SliceWarning,
    pyo3::exceptions::PyUserWarning,
    "What the binary prints as `warning:` lines: an implausible part size without \
     `units_mm`, layers over the cusp bound, open contours that cannot be contained, …"
);

/// Warns `message` (less a leading `warning: `) as an `mlsslice.SliceWarning`.
pub(crate) fn warn(py: Python<'_>, message: &str) -> PyResult<()> {
    let text = message.strip_prefix("warning: ").unwrap_or(message);
    py.import("warnings")?
        .call_method1("warn", (text, py.get_type::<SliceWarning>()))?;
    Ok(())
}

/// An `mlsslice.Error` with `message`, about the keyword `field` (or none).
pub(crate) fn error(py: Python<'_>, field: Option<&str>, message: impl Into<String>) -> PyErr {
    let err = Error::new_err(message.into());
    // Setting an attribute on a fresh exception instance cannot fail in practice; if it
    // did, the class attribute `field = None` (set in __init__.py) still answers.
    let _ = err.value(py).setattr("field", field);
    err
}

/// The keyword argument of `slice` that sets `field`: the binary's flag with `_` for `-`
/// (`hole_weight`, not the setting's `hole_weight_ratio`), `units_mm` for the unit.
pub(crate) fn field_keyword(field: mls_slicer::Field) -> String {
    match field {
        mls_slicer::Field::Units => "units_mm".to_owned(),
        f => f.flag().map_or_else(
            || f.name().to_owned(),
            |flag| flag.trim_start_matches('-').replace('-', "_"),
        ),
    }
}

/// The library's error as a Python exception: file-system errors `OSError`
/// (`FileNotFoundError` for a missing file), everything else `mlsslice.Error` with its
/// `field`.
pub(crate) fn job_error(py: Python<'_>, e: mls_slicer::Error) -> PyErr {
    match e {
        mls_slicer::Error::Io { ref source, .. }
            if source.kind() == std::io::ErrorKind::NotFound =>
        {
            PyFileNotFoundError::new_err(e.to_string())
        }
        mls_slicer::Error::Io { .. } => PyOSError::new_err(e.to_string()),
        mls_slicer::Error::InvalidValue {
            field,
            value,
            ref expected,
        } => {
            let name = field_keyword(field);
            let message = if value.is_nan() {
                format!("{name}: {expected}")
            } else {
                format!("{name} = {}: {expected}", mls_slicer::short(value))
            };
            error(py, Some(&name), message)
        }
        mls_slicer::Error::Input(
            mls_core::MlsError::NonFiniteCoordinate { .. }
            | mls_core::MlsError::TooFewPoints { .. }
            | mls_core::MlsError::DegenerateCloud { .. },
        ) => error(py, Some("points"), e.to_string()),
        e => {
            let field = e.field().map(field_keyword);
            error(py, field.as_deref(), e.to_string())
        }
    }
}

/// A point cloud as read from a file: `points` an (N, 3) float64 array (input units),
/// `normals` an (N, 3) float64 array or None.
#[pyclass(frozen, module = "mlsslice")]
pub struct Cloud {
    /// The positions, (N, 3) float64.
    #[pyo3(get)]
    points: Py<PyArray2<f64>>,
    /// The normals, (N, 3) float64, or None when the file has none.
    #[pyo3(get)]
    normals: Option<Py<PyArray2<f64>>>,
    len: usize,
}

#[pymethods]
impl Cloud {
    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!(
            "Cloud({} points, {})",
            self.len,
            if self.normals.is_some() {
                "with normals"
            } else {
                "no normals"
            }
        )
    }
}

/// Reads a point cloud file as the `mlsslice` binary does: PLY (ASCII or binary),
/// XYZ/TXT/CSV, PCD, OBJ (its vertices), a Stanford `.conf` alignment (its scans merged),
/// or `"synth:SHAPE[:N]"` for a generated test shape (sphere, torus, can, wine-glass,
/// reducer). Raises `FileNotFoundError` for a missing file and `mlsslice.Error` for a
/// malformed one (the message names the line or byte).
#[pyfunction]
fn read(py: Python<'_>, path: PathBuf) -> PyResult<Cloud> {
    let spec = path.to_str().and_then(|s| s.strip_prefix("synth:"));
    let cloud = py.detach(|| match spec {
        Some(spec) => mls_core::synth::from_spec(spec),
        None => mls_core::read_cloud(&path),
    });
    let cloud = cloud.map_err(|e| match e {
        mls_core::MlsError::Io { ref error, .. }
            if error.kind() == std::io::ErrorKind::NotFound =>
        {
            PyFileNotFoundError::new_err(e.to_string())
        }
        mls_core::MlsError::Io { .. } => PyOSError::new_err(e.to_string()),
        e => error(py, None, e.to_string()),
    })?;
    let points = convert::vec3_array(py, &cloud.positions)?;
    let normals = cloud
        .normals
        .as_deref()
        .map(|n| convert::vec3_array(py, n))
        .transpose()?;
    Ok(Cloud {
        points,
        normals,
        len: cloud.len(),
    })
}

/// Slices a point cloud into layers through its MLS surface, as `mlsslice slice` does
/// with the same settings (the defaults are the binary's).
///
/// `points`: an (N, 3) array of any float type and memory order (or a `Cloud`, whose
/// normals are used when `normals` is None), input units. `normals`: (N, 3) or None
/// (then estimated). `axis`: the build axis, default (0, 0, 1) (a sequence or "x,y,z").
/// `cusp`, `chord`: the bounds, input units (None: automatic).
/// `units_mm`: mm per input unit (1000 for metres). `process`: "contours" (None),
/// "fdm" or "slm". `progress`: a callable `(stage, done, total)` called from this
/// thread while the slice runs. `options`: every other flag of `mlsslice slice` with
/// `_` for `-` (`layer_min=`, `containment="excess"`, `infill=0.3`, `seam="rear"`,
/// `h=`, `threads=2`, …; see the README). Raises `mlsslice.Error` (with `.field`) for
/// a bad or unknown option, NaN or empty points; Ctrl-C stops the slice
/// (`KeyboardInterrupt`).
#[pyfunction]
#[pyo3(signature = (points, normals=None, *, axis=None, cusp=None, chord=None, units_mm=None, process=None, progress=None, **options))]
#[expect(clippy::too_many_arguments, reason = "the Python signature")]
fn slice(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    normals: Option<&Bound<'_, PyAny>>,
    axis: Option<&Bound<'_, PyAny>>,
    cusp: Option<&Bound<'_, PyAny>>,
    chord: Option<&Bound<'_, PyAny>>,
    units_mm: Option<&Bound<'_, PyAny>>,
    process: Option<&Bound<'_, PyAny>>,
    progress: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Slices> {
    let (points, normals) = convert::input_points(py, points, normals)?;
    let named = options::Named {
        axis,
        cusp,
        chord,
        units_mm,
        process,
    };
    let job = options::job(py, &points, normals.as_deref(), &named, options)?;
    drop((points, normals));
    let progress = progress.filter(|p| !p.is_none());
    let sliced = run::run(py, job, progress)?;
    // As the binary prints them after the slice.
    for w in &sliced.stats().warnings {
        warn(py, &w.to_string())?;
    }
    Ok(Slices { sliced })
}

/// Slices slab `slab` (from 1) of `slabs` of the file (or `"synth:SHAPE[:N]"`) at `path`
/// with the settings of `slice`, and writes the partial result to `out` (a `.slab` file,
/// as `mlsslice slice PATH --slab K/N -o OUT` does). Returns the points the slab kept.
/// The building block of `mlsslice.distributed.slice`: one call per task.
#[pyfunction]
#[pyo3(signature = (path, slab, slabs, out, *, axis=None, cusp=None, chord=None, units_mm=None, process=None, **options))]
#[expect(clippy::too_many_arguments, reason = "the Python signature")]
fn slice_slab(
    py: Python<'_>,
    path: &str,
    slab: usize,
    slabs: usize,
    out: PathBuf,
    axis: Option<&Bound<'_, PyAny>>,
    cusp: Option<&Bound<'_, PyAny>>,
    chord: Option<&Bound<'_, PyAny>>,
    units_mm: Option<&Bound<'_, PyAny>>,
    process: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<usize> {
    let named = options::Named {
        axis,
        cusp,
        chord,
        units_mm,
        process,
    };
    let base = mls_slicer::Job::from_input(path).map_err(|e| job_error(py, e))?;
    let job = options::job_on(py, base, &named, options)?;
    let part = py
        .detach(|| {
            let part = job.run_slab(slab, slabs)?;
            part.write(&out)?;
            Ok::<_, mls_slicer::Error>(part)
        })
        .map_err(|e| job_error(py, e))?;
    Ok(part.header.points_kept)
}

/// Joins the `.slab` files at `parts` (every slab of one run once, any order), sliced
/// with these settings, into the result the one-machine run in as many slabs gives: the
/// same bytes (`write`). Raises `mlsslice.Error` for a slab missing, repeated, or made
/// with other settings.
#[pyfunction]
#[pyo3(signature = (parts, *, axis=None, cusp=None, chord=None, units_mm=None, process=None, **options))]
#[expect(clippy::too_many_arguments, reason = "the Python signature")]
fn merge_slabs(
    py: Python<'_>,
    parts: Vec<PathBuf>,
    axis: Option<&Bound<'_, PyAny>>,
    cusp: Option<&Bound<'_, PyAny>>,
    chord: Option<&Bound<'_, PyAny>>,
    units_mm: Option<&Bound<'_, PyAny>>,
    process: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Slices> {
    let named = options::Named {
        axis,
        cusp,
        chord,
        units_mm,
        process,
    };
    let base = mls_slicer::Job::from_cloud(mls_core::PointCloud::default());
    let job = options::job_on(py, base, &named, options)?;
    let sliced = py
        .detach(|| {
            let parts = parts
                .iter()
                .map(mls_slicer::SlabPart::read)
                .collect::<Result<Vec<_>, _>>()?;
            job.merge_slabs(parts)
        })
        .map_err(|e| job_error(py, e))?;
    for w in &sliced.stats().warnings {
        warn(py, &w.to_string())?;
    }
    Ok(Slices { sliced })
}

/// Slices the file at `path` in `slabs` slabs on this machine, one after the other (as
/// `mlsslice slice PATH --slabs N`): the peak memory follows the largest slab.
#[pyfunction]
#[pyo3(signature = (path, slabs, *, axis=None, cusp=None, chord=None, units_mm=None, process=None, **options))]
#[expect(clippy::too_many_arguments, reason = "the Python signature")]
fn slice_slabs(
    py: Python<'_>,
    path: &str,
    slabs: usize,
    axis: Option<&Bound<'_, PyAny>>,
    cusp: Option<&Bound<'_, PyAny>>,
    chord: Option<&Bound<'_, PyAny>>,
    units_mm: Option<&Bound<'_, PyAny>>,
    process: Option<&Bound<'_, PyAny>>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Slices> {
    let named = options::Named {
        axis,
        cusp,
        chord,
        units_mm,
        process,
    };
    let base = mls_slicer::Job::from_input(path).map_err(|e| job_error(py, e))?;
    let job = options::job_on(py, base, &named, options)?;
    let sliced = py
        .detach(|| job.run_slabs(slabs))
        .map_err(|e| job_error(py, e))?;
    for w in &sliced.stats().warnings {
        warn(py, &w.to_string())?;
    }
    Ok(Slices { sliced })
}

/// The result of `slice`: the layers, their statistics, the toolpaths of fdm and slm,
/// and every output format written as the binary writes it.
#[pyclass(frozen, module = "mlsslice")]
pub struct Slices {
    sliced: Sliced,
}

#[pymethods]
impl Slices {
    /// The layers, bottom to top: a new list of `Layer` (index, bottom, top, thickness,
    /// slice_height, contours) on each access; input units.
    #[getter]
    fn layers<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        convert::layers(py, self.sliced.layers())
    }

    /// The statistics, a dict: the JSON document's `"stats"` object (counts, the cusp
    /// measured, `warnings`, the stages' `seconds`).
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let text = serde_json::to_string(self.sliced.stats())
            .map_err(|e| error(py, None, e.to_string()))?;
        py.import("json")?.call_method1("loads", (text,))
    }

    /// The process that made the result: "contours", "fdm" or "slm".
    #[getter]
    fn process(&self) -> String {
        self.sliced.process().to_string()
    }

    /// The toolpaths of fdm and slm (None for contours): a list with one dict per layer,
    /// bottom to top, mapping each role present ("skirt", "wall_outer", "wall_inner",
    /// "open_line", "skin", "fill", "contour", "hatch") to a list of (K, 2) float64 arrays
    /// of (u, v) in mm, in print order. A closed loop does not repeat its first point.
    #[getter]
    fn toolpaths<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyList>>> {
        self.sliced
            .toolpaths()
            .map(|tp| convert::toolpaths(py, tp))
            .transpose()
    }

    /// The heights of the toolpath layers, mm above the part's bottom (the G-code's Z):
    /// a list of (bottom, top), one per entry of `toolpaths` (None for contours).
    #[getter]
    fn toolpath_heights(&self) -> Option<Vec<(f64, f64)>> {
        self.sliced
            .toolpaths()
            .map(|tp| tp.layers.iter().map(|l| (l.bottom, l.top)).collect())
    }

    /// Writes the file `path` atomically, the same bytes as `mlsslice slice` writes with
    /// the same settings. `format`: "json", "cli", "cli-binary", "svg" or "gcode" (the
    /// binary's `--format`); None: from the extension (.json .cli .clib .svg .gcode).
    #[pyo3(signature = (path, format=None))]
    fn write(&self, py: Python<'_>, path: PathBuf, format: Option<&str>) -> PyResult<()> {
        let format = format.map(|f| parse_format(py, f)).transpose()?;
        py.detach(|| match format {
            Some(f) => self.sliced.write_as(&path, f),
            None => self.sliced.write(&path),
        })
        .map_err(|e| job_error(py, e))
    }

    /// The JSON document the binary writes (`--format json`): layers, parameters, stats.
    /// Contours only: a result of fdm or slm raises `mlsslice.Error` (write CLI, SVG or
    /// G-code).
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        let mut out = Vec::new();
        py.detach(|| self.sliced.write_to(&mut out, Format::Json))
            .map_err(|e| job_error(py, e))?;
        String::from_utf8(out).map_err(|e| error(py, None, e.to_string()))
    }

    /// The file `write` would write in `format`, as bytes.
    fn to_bytes(&self, py: Python<'_>, format: &str) -> PyResult<Vec<u8>> {
        let format = parse_format(py, format)?;
        let mut out = Vec::new();
        py.detach(|| self.sliced.write_to(&mut out, format))
            .map_err(|e| job_error(py, e))?;
        Ok(out)
    }

    /// The summary the binary prints after writing `path` in `format`.
    fn summary(&self, py: Python<'_>, format: &str, path: PathBuf) -> PyResult<String> {
        Ok(self.sliced.summary(parse_format(py, format)?, &path))
    }

    fn __len__(&self) -> usize {
        self.sliced.layers().len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Slices({} layers, process {})",
            self.sliced.layers().len(),
            self.sliced.process()
        )
    }
}

/// A format by the binary's `--format` name.
fn parse_format(py: Python<'_>, name: &str) -> PyResult<Format> {
    name.parse::<Format>()
        .map_err(|e| error(py, Some("format"), e.to_string()))
}

/// The native module.
#[pymodule]
fn _mlsslice(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add("SliceWarning", m.py().get_type::<SliceWarning>())?;
    m.add_class::<Cloud>()?;
    m.add_class::<Slices>()?;
    m.add_class::<convert::Layer>()?;
    m.add_class::<convert::Contour>()?;
    m.add_function(wrap_pyfunction!(read, m)?)?;
    m.add_function(wrap_pyfunction!(slice, m)?)?;
    m.add_function(wrap_pyfunction!(slice_slab, m)?)?;
    m.add_function(wrap_pyfunction!(merge_slabs, m)?)?;
    m.add_function(wrap_pyfunction!(slice_slabs, m)?)?;
    m.add("OPTIONS", options::OPTION_NAMES.to_vec())?;
    Ok(())
}
