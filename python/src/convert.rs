//! Between numpy arrays and the library's types: the input points, and the result's
//! layers, contours and toolpaths as Python objects.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray as _, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use mls_core::Vec3;
use mls_slicer::Toolpaths;

use crate::error;

/// `n` rows of `width` float64 as an (n, width) array.
fn array(py: Python<'_>, rows: usize, width: usize, flat: Vec<f64>) -> PyResult<Py<PyArray2<f64>>> {
    let a = Array2::from_shape_vec((rows, width), flat)
        .map_err(|e| error(py, None, format!("internal: {e}")))?;
    Ok(a.into_pyarray(py).unbind())
}

/// Points as an (N, 3) float64 array.
pub(crate) fn vec3_array(py: Python<'_>, points: &[Vec3]) -> PyResult<Py<PyArray2<f64>>> {
    let flat = points.iter().flat_map(Vec3::to_array).collect();
    array(py, points.len(), 3, flat)
}

/// `obj` as rows of three float64: any (N, 3) array-like of numbers, of any dtype and
/// memory order (numpy converts it to contiguous float64). `name` is the keyword
/// (`points`, `normals`) the errors name.
fn rows3(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Vec<[f64; 3]>> {
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    let arr = np
        .call_method("ascontiguousarray", (obj,), Some(&kwargs))
        .map_err(|e| {
            error(
                py,
                Some(name),
                format!("{name} must be an (N, 3) array of numbers: {e}"),
            )
        })?;
    let shape: Vec<usize> = arr.getattr("shape")?.extract()?;
    if shape.len() != 2 || shape.get(1) != Some(&3) {
        return Err(error(
            py,
            Some(name),
            format!("{name} must be an (N, 3) array, got shape {shape:?}"),
        ));
    }
    if shape.first() == Some(&0) {
        return Err(error(
            py,
            Some(name),
            format!("{name} is empty: give at least one point"),
        ));
    }
    let arr: PyReadonlyArray2<'_, f64> = arr.extract()?;
    let flat = arr
        .as_slice()
        .map_err(|e| error(py, Some(name), format!("{name}: {e}")))?;
    let rows: Vec<[f64; 3]> = flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
    if let Some(i) = rows.iter().position(|r| !r.iter().all(|v| v.is_finite())) {
        return Err(error(
            py,
            Some(name),
            format!("{name}[{i}] is not finite (NaN or infinite): {:?}", rows[i]),
        ));
    }
    Ok(rows)
}

/// Points or normals as the library takes them.
pub(crate) type Rows = Vec<[f64; 3]>;

/// The points (and normals) `slice` was given: arrays, or a `Cloud` (its normals when
/// none are given).
pub(crate) fn input_points(
    py: Python<'_>,
    points: &Bound<'_, PyAny>,
    normals: Option<&Bound<'_, PyAny>>,
) -> PyResult<(Rows, Option<Rows>)> {
    let normals = normals.filter(|n| !n.is_none());
    if let Ok(cloud) = points.cast::<crate::Cloud>() {
        let cloud = cloud.get();
        let p = rows3(py, cloud.points.bind(py).as_any(), "points")?;
        let n = match (normals, &cloud.normals) {
            (Some(n), _) => Some(rows3(py, n, "normals")?),
            (None, Some(n)) => Some(rows3(py, n.bind(py).as_any(), "normals")?),
            (None, None) => None,
        };
        return Ok((p, n));
    }
    let p = rows3(py, points, "points")?;
    let n = normals.map(|n| rows3(py, n, "normals")).transpose()?;
    Ok((p, n))
}

/// One closed loop or open polyline of a layer.
#[pyclass(frozen, module = "mlsslice")]
pub struct Contour {
    /// The points, (M, 3) float64, input units, on the slice plane; a closed loop does not
    /// repeat its first point.
    #[pyo3(get)]
    points: Py<PyArray2<f64>>,
    /// Whether the last point connects to the first.
    #[pyo3(get)]
    closed: bool,
    /// Whether the loop bounds a hole (clockwise seen from +axis).
    #[pyo3(get)]
    hole: bool,
}

#[pymethods]
impl Contour {
    fn __len__(&self, py: Python<'_>) -> usize {
        self.points.bind(py).len().unwrap_or(0)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Contour({} points, {}{})",
            self.__len__(py),
            if self.closed { "closed" } else { "open" },
            if self.hole { ", hole" } else { "" }
        )
    }
}

/// One layer: the slab from `bottom` to `top` along the axis (input units), cut at
/// `slice_height`.
#[pyclass(frozen, module = "mlsslice")]
pub struct Layer {
    /// 0-based, bottom-up.
    #[pyo3(get)]
    index: usize,
    /// The slab's lower bound, height along the axis.
    #[pyo3(get)]
    bottom: f64,
    /// The slab's upper bound.
    #[pyo3(get)]
    top: f64,
    /// `top - bottom`.
    #[pyo3(get)]
    thickness: f64,
    /// The height of the plane the contours were cut at.
    #[pyo3(get)]
    slice_height: f64,
    /// The contours (a list of `Contour`), outer loops before their holes.
    #[pyo3(get)]
    contours: Py<PyList>,
}

#[pymethods]
impl Layer {
    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "Layer(index={}, bottom={}, top={}, {} contours)",
            self.index,
            self.bottom,
            self.top,
            self.contours.bind(py).len()
        )
    }
}

/// The layers as a list of `Layer`.
pub(crate) fn layers<'py>(
    py: Python<'py>,
    layers: &[mls_slicer::Layer],
) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for l in layers {
        let contours = PyList::empty(py);
        for c in &l.contours {
            contours.append(Contour {
                points: vec3_array(py, &c.points)?,
                closed: c.closed,
                hole: c.hole,
            })?;
        }
        list.append(Layer {
            index: l.index,
            bottom: l.bottom,
            top: l.top,
            thickness: l.thickness,
            slice_height: l.slice_height,
            contours: contours.unbind(),
        })?;
    }
    Ok(list)
}

/// The toolpaths as a list of dicts role → list of (K, 2) arrays, one dict per layer.
pub(crate) fn toolpaths<'py>(py: Python<'py>, tp: &Toolpaths) -> PyResult<Bound<'py, PyList>> {
    let list = PyList::empty(py);
    for layer in &tp.layers {
        let roles = PyDict::new(py);
        for path in &layer.paths {
            // The role's serde name (`wall-outer`), in Python's spelling.
            let role = serde_json::to_value(path.role)
                .ok()
                .and_then(|v| v.as_str().map(|s| s.replace('-', "_")))
                .unwrap_or_else(|| format!("{:?}", path.role).to_lowercase());
            let flat = path.points.iter().flatten().copied().collect();
            let points = array(py, path.points.len(), 2, flat)?;
            match roles.get_item(&role)? {
                Some(paths) => paths.cast::<PyList>()?.append(points)?,
                None => roles.set_item(&role, PyList::new(py, [points])?)?,
            }
        }
        list.append(roles)?;
    }
    Ok(list)
}
