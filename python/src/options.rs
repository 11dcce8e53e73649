//! The keyword arguments of `slice` → a [`Job`], mapped as the binary maps its flags
//! (`crates/slicer-cli/src/bin/mlsslice/job.rs`, `slice_job`): the same settings, the
//! same defaults, the same checks. Each keyword is a flag of `mlsslice slice` with `_`
//! for `-`.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use mls_core::{
    CurvatureEstimator, DataEdge, Limits, OutlierFilter, Scale, SurfaceKind, SurfaceOptions, Vec3,
};
use mls_slicer::{
    Containment, ContourOptions, GcodeTemplate, Job, MachineSettings, MethodSetting, Process,
    ProcessKind, PrusaConfig, Restack, Seam, SliceSettings, SupportMode,
};

use crate::{error, job_error};

/// The keywords `slice` names in its signature (the rest come through `**options`).
pub(crate) struct Named<'a, 'py> {
    pub axis: Option<&'a Bound<'py, PyAny>>,
    pub cusp: Option<&'a Bound<'py, PyAny>>,
    pub chord: Option<&'a Bound<'py, PyAny>>,
    pub units_mm: Option<&'a Bound<'py, PyAny>>,
    pub process: Option<&'a Bound<'py, PyAny>>,
}

/// The machine settings that are plain numbers, by keyword (`MachineSettings` field of
/// the same name).
macro_rules! machine_reals {
    ($($name:ident),* $(,)?) => {
        const MACHINE_REALS: &[&str] = &[$(stringify!($name)),*];
        fn set_machine_real(m: &mut MachineSettings, name: &str, v: f64) -> bool {
            match name {
                $(stringify!($name) => m.$name = Some(v),)*
                _ => return false,
            }
            true
        }
    };
}

machine_reals!(
    nozzle,
    line_width,
    infill,
    infill_angle,
    top_thickness,
    bottom_thickness,
    first_layer_height,
    z_step,
    layer_step,
    shell,
    filament,
    temperature,
    bed_temperature,
    print_speed,
    first_layer_speed,
    travel_speed,
    retract,
    retract_speed,
    beam_offset,
    hatch_spacing,
    hatch_angle,
    hatch_rotation,
    hatch_stripes,
    resolution,
    skirt_distance,
    brim_width,
    acceleration,
    infill_overlap,
    support_angle,
    support_spacing,
    support_z_gap,
    support_xy_gap,
    bridge_speed,
);

/// Every keyword of `slice` but `points`, `normals` and `progress`: the flags of
/// `mlsslice slice` (less `--output`, `--format`, `--quiet`), with `_` for `-`.
pub(crate) const OPTION_NAMES: &[&str] = &[
    "axis",
    "cusp",
    "chord",
    "units_mm",
    "process",
    // the layers
    "layer_min",
    "layer_max",
    "uniform",
    "containment",
    "threads",
    "close_gaps",
    "r_max",
    "hole_weight",
    "data_edge",
    "restack",
    "method",
    "band",
    // the input
    "outliers",
    "outlier_neighbors",
    "max_points",
    "max_memory",
    // the surface
    "surface",
    "h",
    "h_factor",
    "cutoff",
    "recompute_normals",
    "normal_neighbors",
    "normal_smoothing",
    "curvature",
    // the machine (mm, °C, mm/s, degrees)
    "perimeters",
    "skirt_loops",
    "seam",
    "bed_size",
    "start_gcode",
    "end_gcode",
    "config",
    "nozzle",
    "line_width",
    "infill",
    "infill_angle",
    "top_thickness",
    "bottom_thickness",
    "first_layer_height",
    "z_step",
    "layer_step",
    "shell",
    "filament",
    "temperature",
    "bed_temperature",
    "print_speed",
    "first_layer_speed",
    "travel_speed",
    "retract",
    "retract_speed",
    "beam_offset",
    "hatch_spacing",
    "hatch_angle",
    "hatch_rotation",
    "hatch_stripes",
    "resolution",
    "skirt_distance",
    "brim_width",
    "acceleration",
    "infill_overlap",
    "supports",
    "support_angle",
    "support_spacing",
    "support_interface_layers",
    "support_z_gap",
    "support_xy_gap",
    "bridge_speed",
];

/// A keyword's value, read with the keyword's name in every error.
struct Value<'a, 'py> {
    name: &'a str,
    value: &'a Bound<'py, PyAny>,
}

impl Value<'_, '_> {
    fn py(&self) -> Python<'_> {
        self.value.py()
    }

    fn bad(&self, expected: &str) -> PyErr {
        let shown = self
            .value
            .repr()
            .map_or_else(|_| "?".to_owned(), |r| r.to_string());
        error(
            self.py(),
            Some(self.name),
            format!("{} = {shown}: {expected}", self.name),
        )
    }

    /// A number (an int or a float, not a bool or a string).
    fn real(&self) -> PyResult<f64> {
        if self.value.is_instance_of::<pyo3::types::PyBool>()
            || self.value.is_instance_of::<PyString>()
        {
            return Err(self.bad("expected a number"));
        }
        self.value
            .extract::<f64>()
            .map_err(|_| self.bad("expected a number"))
    }

    /// A whole number ≥ 0.
    fn count(&self) -> PyResult<usize> {
        if self.value.is_instance_of::<pyo3::types::PyBool>() {
            return Err(self.bad("expected a whole number"));
        }
        self.value
            .extract::<usize>()
            .map_err(|_| self.bad("expected a whole number ≥ 0"))
    }

    fn boolean(&self) -> PyResult<bool> {
        self.value
            .extract::<bool>()
            .map_err(|_| self.bad("expected True or False"))
    }

    /// One of `choices`, by name (case-insensitive).
    fn choice<T: Copy>(&self, choices: &[(&str, T)]) -> PyResult<T> {
        let names: Vec<&str> = choices.iter().map(|(n, _)| *n).collect();
        let expected = format!("expected one of {}", names.join(", "));
        let text = self
            .value
            .extract::<String>()
            .map_err(|_| self.bad(&expected))?;
        choices
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(&text))
            .map(|(_, v)| *v)
            .ok_or_else(|| self.bad(&expected))
    }

    /// `on`/`off` (or True/False).
    fn switch(&self) -> PyResult<bool> {
        if let Ok(b) = self.value.extract::<bool>() {
            return Ok(b);
        }
        self.choice(&[("on", true), ("off", false)])
    }

    /// A vector of three finite numbers (a sequence or an `x,y,z` string, as `--axis`).
    fn vec3(&self) -> PyResult<Vec3> {
        let expected = "expected three finite numbers (x, y, z)";
        let parts: Vec<f64> = if let Ok(text) = self.value.extract::<String>() {
            text.split(|c: char| c == ',' || c.is_whitespace())
                .filter(|s| !s.is_empty())
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|_| self.bad(expected))?
        } else {
            self.value
                .extract::<Vec<f64>>()
                .map_err(|_| self.bad(expected))?
        };
        match parts.as_slice() {
            [x, y, z] if parts.iter().all(|v| v.is_finite()) => Ok(Vec3::new(*x, *y, *z)),
            _ => Err(self.bad(expected)),
        }
    }

    /// Two numbers (x, y) in mm, as `--bed-size` (a sequence or an `X,Y` string).
    fn pair(&self) -> PyResult<[f64; 2]> {
        let expected = "expected two numbers (x, y) in mm, such as (220, 220)";
        let parts: Vec<f64> = if let Ok(text) = self.value.extract::<String>() {
            text.split(|c: char| c == ',' || c == 'x' || c.is_whitespace())
                .filter(|s| !s.is_empty())
                .map(str::parse)
                .collect::<Result<_, _>>()
                .map_err(|_| self.bad(expected))?
        } else {
            self.value
                .extract::<Vec<f64>>()
                .map_err(|_| self.bad(expected))?
        };
        match parts.as_slice() {
            [x, y] => Ok([*x, *y]),
            _ => Err(self.bad(expected)),
        }
    }

    /// A G-code template file, read and checked as the binary reads `--start-gcode`.
    fn template(&self) -> PyResult<GcodeTemplate> {
        /// The largest template read, bytes (the binary's limit).
        const MAX_TEMPLATE_BYTES: u64 = 1 << 20;
        let path: PathBuf = self
            .value
            .extract()
            .map_err(|_| self.bad("expected the path of a template file"))?;
        let fail = |what: String| {
            error(
                self.py(),
                Some(self.name),
                format!("{} {}: {what}", self.name, path.display()),
            )
        };
        let meta =
            std::fs::metadata(&path).map_err(|e| fail(format!("cannot read the template: {e}")))?;
        if !meta.is_file() {
            return Err(fail(
                "a template must be a regular file (not a device, FIFO or folder)".to_owned(),
            ));
        }
        if meta.len() > MAX_TEMPLATE_BYTES {
            return Err(fail(format!(
                "the template is {} bytes, more than {MAX_TEMPLATE_BYTES} (1 MiB)",
                meta.len()
            )));
        }
        let text = std::fs::read_to_string(&path)
            .map_err(|e| fail(format!("cannot read the template: {e}")))?;
        GcodeTemplate::parse(&text).map_err(|e| fail(e.to_string()))
    }

    /// A PrusaSlicer config file, read as the binary reads `--config`.
    fn config(&self) -> PyResult<PrusaConfig> {
        let path: PathBuf = self
            .value
            .extract()
            .map_err(|_| self.bad("expected the path of a PrusaSlicer .ini"))?;
        PrusaConfig::read(&path)
            .map_err(|e| error(self.py(), Some(self.name), format!("{}: {e}", self.name)))
    }

    /// `--max-memory`: bytes (an int), or a size with K, M, G or T (powers of 1024).
    fn memory(&self) -> PyResult<u64> {
        let expected = "expected bytes or a size such as \"512M\" or \"8G\"";
        if let Ok(n) = self.value.extract::<u64>() {
            return if n > 0 {
                Ok(n)
            } else {
                Err(self.bad("give a positive size"))
            };
        }
        let text = self
            .value
            .extract::<String>()
            .map_err(|_| self.bad(expected))?;
        Limits::parse_memory(&text).ok_or_else(|| self.bad(expected))
    }
}

/// The binary's `--surface`, `--curvature`, … choices.
const SURFACES: &[(&str, SurfaceKind)] =
    &[("apss", SurfaceKind::Apss), ("ak", SurfaceKind::AmentaKil)];
const CURVATURES: &[(&str, CurvatureEstimator)] = &[
    ("auto", CurvatureEstimator::Auto),
    ("closed", CurvatureEstimator::ClosedForm),
    ("quadric", CurvatureEstimator::DEFAULT),
    ("smoothed", CurvatureEstimator::DEFAULT_SMOOTHED),
];
const CONTAINMENTS: &[(&str, Containment)] = &[
    ("mid", Containment::Mid),
    ("excess", Containment::Excess),
    ("deficient", Containment::Deficient),
];
const RESTACKS: &[(&str, Restack)] = &[
    ("on", Restack::Runs),
    ("off", Restack::Off),
    ("all", Restack::All),
];
const PROCESSES: &[(&str, ProcessKind)] = &[
    ("contours", ProcessKind::Contours),
    ("fdm", ProcessKind::Fdm),
    ("slm", ProcessKind::Slm),
];
const SUPPORTS: &[(&str, SupportMode)] = &[
    ("none", SupportMode::None),
    ("buildplate", SupportMode::Buildplate),
    ("everywhere", SupportMode::Everywhere),
];

const SEAMS: &[(&str, Seam)] = &[
    ("aligned", Seam::Aligned),
    ("nearest", Seam::Nearest),
    ("rear", Seam::Rear),
    ("random", Seam::Random),
];
/// `--method`: true for the projection baseline.
const METHODS: &[(&str, bool)] = &[("mls", false), ("projection", true)];

/// The job of `slice(points, normals, **keywords)`, every keyword checked before
/// anything runs, built as `mlsslice slice` builds its job from the same flags.
pub(crate) fn job(
    py: Python<'_>,
    points: &[[f64; 3]],
    normals: Option<&[[f64; 3]]>,
    named: &Named<'_, '_>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Job> {
    let base = Job::from_points(points, normals).map_err(|e| job_error(py, e))?;
    job_on(py, base, named, options)
}

/// [`job`] on the input of `base` (a file, or no points at all for a merge).
pub(crate) fn job_on(
    py: Python<'_>,
    base: Job,
    named: &Named<'_, '_>,
    options: Option<&Bound<'_, PyDict>>,
) -> PyResult<Job> {
    // The keywords given (None is "not given", as a flag left out).
    let mut given: Vec<(String, Bound<'_, PyAny>)> = Vec::new();
    for (name, value) in [
        ("axis", named.axis),
        ("cusp", named.cusp),
        ("chord", named.chord),
        ("units_mm", named.units_mm),
        ("process", named.process),
    ] {
        if let Some(v) = value.filter(|v| !v.is_none()) {
            given.push((name.to_owned(), v.clone()));
        }
    }
    if let Some(options) = options {
        for (k, v) in options.iter() {
            let name: String = k.extract()?;
            if !OPTION_NAMES.contains(&name.as_str())
                || ["points", "normals", "progress"].contains(&name.as_str())
            {
                return Err(unknown(py, &name));
            }
            if !v.is_none() {
                given.push((name, v));
            }
        }
    }

    // What the binary's flags default to.
    let mut settings = SliceSettings::default();
    let mut machine = MachineSettings::default();
    let mut kind = ProcessKind::Contours;
    let mut start_gcode = None;
    let mut end_gcode = None;
    let mut config = None;
    let mut axis = Vec3::Z;
    let mut containment = Containment::Mid;
    let mut close_gaps = 0.0;
    let mut hole_weight = ContourOptions::DEFAULT_HOLE_WEIGHT_RATIO;
    let mut data_edge = None;
    let mut restack = Restack::Runs;
    let mut projection = false;
    let mut band = None;
    let mut threads = None;
    let mut outliers = None;
    let mut outlier_neighbors = OutlierFilter::DEFAULT_NEIGHBORS;
    let mut limits = Limits::default();
    let mut surface = SurfaceKind::Apss;
    let mut h: Option<Scale> = None;
    let mut h_factor = None;
    let mut cutoff = SurfaceOptions::DEFAULT_CUTOFF;
    let mut recompute_normals = false;
    let mut normal_neighbors = SurfaceOptions::DEFAULT_NORMAL_NEIGHBORS;
    let mut normal_smoothing = None;
    let mut curvature = CurvatureEstimator::Auto;

    for (name, value) in &given {
        let v = Value { name, value };
        match name.as_str() {
            "axis" => axis = v.vec3()?,
            "cusp" => settings.cusp = Some(v.real()?),
            "chord" => settings.chord = Some(v.real()?),
            "units_mm" => settings.units = Some(v.real()?),
            "process" => kind = v.choice(PROCESSES)?,
            "layer_min" => settings.layer_min = Some(v.real()?),
            "layer_max" => settings.layer_max = Some(v.real()?),
            "uniform" => settings.uniform = Some(v.real()?),
            "containment" => containment = v.choice(CONTAINMENTS)?,
            "threads" => threads = Some(v.count()?),
            "close_gaps" => close_gaps = v.real()?,
            "r_max" => settings.r_max = Some(v.real()?),
            "hole_weight" => hole_weight = v.real()?,
            "data_edge" => data_edge = Some(v.switch()?),
            "restack" => {
                restack = match value.extract::<bool>() {
                    Ok(true) => Restack::Runs,
                    Ok(false) => Restack::Off,
                    Err(_) => v.choice(RESTACKS)?,
                };
            }
            "method" => projection = v.choice(METHODS)?,
            "band" => band = Some(v.real()?),
            "outliers" => {
                // `--outliers` alone is 3 standard deviations.
                outliers = Some(match value.extract::<bool>() {
                    Ok(true) => 3.0,
                    Ok(false) => continue,
                    Err(_) => v.real()?,
                });
            }
            "outlier_neighbors" => outlier_neighbors = v.count()?,
            "max_points" => {
                let n = v.count()?;
                if n == 0 {
                    return Err(v.bad("allow at least one point"));
                }
                limits = limits.with_max_points(n as u64);
            }
            "max_memory" => limits = limits.with_max_memory(v.memory()?),
            "surface" => surface = v.choice(SURFACES)?,
            "h" => {
                h = Some(if let Ok(text) = value.extract::<String>() {
                    match text.to_ascii_lowercase().as_str() {
                        "auto" => continue,
                        "data" => SurfaceOptions::DEFAULT_FROM_DATA,
                        "local" => SurfaceOptions::DEFAULT_LOCAL,
                        _ => {
                            return Err(v.bad(
                                "expected a positive length, \"auto\", \"data\" or \"local\"",
                            ));
                        }
                    }
                } else {
                    let h = v.real()?;
                    if !(h.is_finite() && h > 0.0) {
                        return Err(
                            v.bad("h must be a positive length in input units, or \"auto\"")
                        );
                    }
                    Scale::Fixed(h)
                });
            }
            "h_factor" => h_factor = Some(v.real()?),
            "cutoff" => cutoff = v.real()?,
            "recompute_normals" => recompute_normals = v.boolean()?,
            "normal_neighbors" => normal_neighbors = v.count()?,
            "normal_smoothing" => {
                if let Ok(text) = value.extract::<String>()
                    && text.eq_ignore_ascii_case("auto")
                {
                    normal_smoothing = None;
                } else {
                    match v.count() {
                        Ok(n) if n <= 16 => normal_smoothing = Some(n),
                        _ => {
                            return Err(v.bad(
                                "expected \"auto\" or a number of passes from 0 to 16 (2 is usual)",
                            ));
                        }
                    }
                }
            }
            "curvature" => curvature = v.choice(CURVATURES)?,
            "perimeters" => machine.perimeters = Some(v.count()?),
            "skirt_loops" => machine.skirt_loops = Some(v.count()?),
            "seam" => machine.seam = Some(v.choice(SEAMS)?),
            "supports" => machine.supports = Some(v.choice(SUPPORTS)?),
            "support_interface_layers" => {
                machine.support_interface_layers = Some(v.count()?);
            }
            "bed_size" => machine.bed = Some(v.pair()?),
            "start_gcode" => start_gcode = Some(v.template()?),
            "end_gcode" => end_gcode = Some(v.template()?),
            "config" => config = Some(v.config()?),
            other if MACHINE_REALS.contains(&other) => {
                set_machine_real(&mut machine, other, v.real()?);
            }
            other => return Err(unknown(py, other)),
        }
    }

    // As `slice_settings` of the binary: the keywords given win over the config.
    if let Some(c) = &config {
        if let Some(w) = c.warning() {
            crate::warn(py, &format!("config: {w}"))?;
        }
        machine = machine.or(&c.machine);
        start_gcode = start_gcode.or_else(|| c.start_gcode.clone());
        end_gcode = end_gcode.or_else(|| c.end_gcode.clone());
    }
    settings.process = kind;
    settings.machine = machine;
    settings.axis = axis;
    settings.containment = containment;
    settings.close_gaps = close_gaps;
    settings.hole_weight_ratio = hole_weight;
    settings.data_edge = data_edge.map(|on| on.then_some(DataEdge::DEFAULT));
    settings.restack = restack;
    settings.method = if projection {
        MethodSetting::Projection { band }
    } else {
        MethodSetting::Mls
    };
    settings.validate().map_err(|e| job_error(py, e))?;

    // As `surface_options` of the binary.
    let scale = match h {
        Some(scale) => scale,
        None => match h_factor {
            Some(factor) => Scale::Auto { factor },
            None => SurfaceOptions::DEFAULT_SCALE,
        },
    };
    let mut surface_options = SurfaceOptions::default()
        .with_kind(surface)
        .with_scale(scale)
        .with_cutoff(cutoff)
        .with_recompute_normals(recompute_normals);
    surface_options.normal_neighbors = normal_neighbors;
    surface_options = surface_options.with_curvature(curvature);
    surface_options.normal_smoothing = normal_smoothing;

    // As `slice_job` of the binary.
    let mut process = Process::of(kind).with_machine(settings.machine);
    if let Some(start) = start_gcode {
        process = process.start_gcode(start);
    }
    if let Some(end) = end_gcode {
        process = process.end_gcode(end);
    }
    let mut job = base
        .limits(limits)
        .settings(settings)
        .process(process)
        .surface_options(surface_options)
        .threads(threads);
    if let Some(std_ratio) = outliers {
        job = job.outliers(std_ratio, outlier_neighbors);
    }
    job.check().map_err(|e| job_error(py, e))?;
    Ok(job)
}

/// The error of a keyword `slice` does not take, with the nearest ones it does.
fn unknown(py: Python<'_>, name: &str) -> PyErr {
    let mut near: Vec<&str> = OPTION_NAMES
        .iter()
        .copied()
        .filter(|o| o.contains(name) || name.contains(o) || shares_words(o, name))
        .collect();
    near.truncate(4);
    let hint = if near.is_empty() {
        "see mlsslice.OPTIONS for the options".to_owned()
    } else {
        format!("did you mean {}?", near.join(", "))
    };
    error(py, Some(name), format!("unknown option {name:?}: {hint}"))
}

/// Whether two keywords share a word of three letters or more (`infil_angle` ~ `infill_angle`).
fn shares_words(a: &str, b: &str) -> bool {
    a.split('_')
        .filter(|w| w.len() >= 3)
        .any(|w| b.split('_').any(|x| x == w))
}
