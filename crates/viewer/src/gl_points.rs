//! The GPU renderer of the 3D view: points and line segments in vertex buffers uploaded
//! once per change of the geometry, drawn each frame with one view-projection uniform.
//!
//! This is the one module that calls OpenGL, which glow exposes as `unsafe` functions: the
//! GL context must be current and the handles must come from it. eframe's glow backend
//! runs paint callbacks with its context current on the painting thread, and every handle
//! here is created from, and used only with, that one context.
#![allow(unsafe_code)]

use std::sync::Arc;

use eframe::egui_glow;
use eframe::glow::{self, HasContext as _};

/// Buffers and program on the GPU.
#[derive(Debug)]
pub struct PointRenderer {
    program: glow::Program,
    u_mvp: Option<glow::UniformLocation>,
    u_point_size: Option<glow::UniformLocation>,
    u_depth_bias: Option<glow::UniformLocation>,
    points: Buffer,
    lines: Buffer,
    /// The [`crate::Document::generation`] whose geometry is uploaded.
    uploaded: Option<u64>,
}

#[derive(Debug)]
struct Buffer {
    vao: glow::VertexArray,
    vbo: glow::Buffer,
    count: i32,
}

/// What one frame draws.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Column-major view-projection matrix.
    pub mvp: [f32; 16],
    /// Point size in physical pixels.
    pub point_size: f32,
    /// The geometry generation; uploaded when it differs from the last one.
    pub generation: u64,
    /// The geometry (shared, so the callback does not copy it).
    pub geometry: Arc<crate::Geometry>,
}

const VERTEX: &str = r"
#ifdef NEW_SHADER_INTERFACE
#define IN in
#define OUT out
#else
#define IN attribute
#define OUT varying
#endif
uniform mat4 u_mvp;
uniform float u_point_size;
uniform float u_depth_bias;
IN vec3 a_pos;
IN vec3 a_color;
OUT vec3 v_color;
void main() {
    gl_Position = u_mvp * vec4(a_pos, 1.0);
    // Lines (contours, normals) are pulled towards the eye a little, so the points they
    // lie on do not hide them.
    gl_Position.z -= u_depth_bias * gl_Position.w;
    gl_PointSize = u_point_size;
    v_color = a_color;
}
";

const FRAGMENT: &str = r"
#ifdef GL_ES
precision mediump float;
#endif
#ifdef NEW_SHADER_INTERFACE
in vec3 v_color;
out vec4 f_color;
#define FRAG f_color
#else
varying vec3 v_color;
#define FRAG gl_FragColor
#endif
void main() {
    FRAG = vec4(v_color, 1.0);
}
";

impl PointRenderer {
    /// Compiles the shaders and creates the (empty) buffers.
    ///
    /// # Errors
    /// The GL's message when a shader does not compile or link, or an object cannot be
    /// created.
    pub fn new(gl: &glow::Context) -> Result<Self, String> {
        let version = egui_glow::ShaderVersion::get(gl);
        let prefix = format!(
            "{}{}",
            version.version_declaration(),
            if version.is_new_shader_interface() {
                "#define NEW_SHADER_INTERFACE\n"
            } else {
                ""
            }
        );
        // SAFETY: `gl` is the current context (eframe's creation context or a paint
        // callback); every object is created here from it and checked before use.
        unsafe {
            let program = gl.create_program()?;
            let mut shaders = Vec::new();
            for (kind, source) in [
                (glow::VERTEX_SHADER, VERTEX),
                (glow::FRAGMENT_SHADER, FRAGMENT),
            ] {
                let shader = gl.create_shader(kind)?;
                gl.shader_source(shader, &format!("{prefix}{source}"));
                gl.compile_shader(shader);
                if !gl.get_shader_compile_status(shader) {
                    return Err(gl.get_shader_info_log(shader));
                }
                gl.attach_shader(program, shader);
                shaders.push(shader);
            }
            gl.bind_attrib_location(program, 0, "a_pos");
            gl.bind_attrib_location(program, 1, "a_color");
            gl.link_program(program);
            if !gl.get_program_link_status(program) {
                return Err(gl.get_program_info_log(program));
            }
            for shader in shaders {
                gl.detach_shader(program, shader);
                gl.delete_shader(shader);
            }
            let u_mvp = gl.get_uniform_location(program, "u_mvp");
            let u_point_size = gl.get_uniform_location(program, "u_point_size");
            let u_depth_bias = gl.get_uniform_location(program, "u_depth_bias");
            let points = Buffer::new(gl)?;
            let lines = Buffer::new(gl)?;
            Ok(Self {
                program,
                u_mvp,
                u_point_size,
                u_depth_bias,
                points,
                lines,
                uploaded: None,
            })
        }
    }

    /// Draws one frame into the current viewport (set by egui to the callback's rect),
    /// uploading the geometry first if it changed.
    pub fn paint(
        &mut self,
        gl: &glow::Context,
        frame: &Frame,
        clip: &egui::epaint::ViewportInPixels,
    ) {
        if self.uploaded != Some(frame.generation) {
            self.points.upload(gl, &frame.geometry.points);
            self.lines.upload(gl, &frame.geometry.lines);
            self.uploaded = Some(frame.generation);
        }
        // SAFETY: the context is current (paint callback); program, buffers and uniform
        // locations were made from it in `new`; the draw counts are the uploaded lengths.
        unsafe {
            gl.enable(glow::SCISSOR_TEST);
            gl.scissor(
                clip.left_px,
                clip.from_bottom_px,
                clip.width_px,
                clip.height_px,
            );
            gl.clear_color(20.0 / 255.0, 20.0 / 255.0, 26.0 / 255.0, 1.0);
            gl.clear_depth_f32(1.0);
            gl.clear(glow::COLOR_BUFFER_BIT | glow::DEPTH_BUFFER_BIT);
            gl.enable(glow::DEPTH_TEST);
            gl.depth_func(glow::LEQUAL);
            gl.disable(glow::BLEND);
            if !egui_glow::ShaderVersion::get(gl).is_embedded() {
                gl.enable(glow::PROGRAM_POINT_SIZE);
            }
            gl.use_program(Some(self.program));
            gl.uniform_matrix_4_f32_slice(self.u_mvp.as_ref(), false, &frame.mvp);
            gl.uniform_1_f32(self.u_point_size.as_ref(), frame.point_size);
            gl.uniform_1_f32(self.u_depth_bias.as_ref(), 0.0);
            self.points.draw(gl, glow::POINTS);
            gl.uniform_1_f32(self.u_depth_bias.as_ref(), 0.002);
            self.lines.draw(gl, glow::LINES);
            gl.bind_vertex_array(None);
            gl.use_program(None);
            gl.disable(glow::DEPTH_TEST);
        }
    }

    /// Frees the GPU objects.
    pub fn destroy(&self, gl: &glow::Context) {
        // SAFETY: the objects were created from `gl` and are not used after this.
        unsafe {
            gl.delete_program(self.program);
            for b in [&self.points, &self.lines] {
                gl.delete_vertex_array(b.vao);
                gl.delete_buffer(b.vbo);
            }
        }
    }
}

impl Buffer {
    fn new(gl: &glow::Context) -> Result<Self, String> {
        // SAFETY: current context; the attribute layout matches `[f32; 6]` vertices
        // (position at 0, colour at 12 bytes, stride 24).
        unsafe {
            let vao = gl.create_vertex_array()?;
            let vbo = gl.create_buffer()?;
            gl.bind_vertex_array(Some(vao));
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(vbo));
            gl.enable_vertex_attrib_array(0);
            gl.vertex_attrib_pointer_f32(0, 3, glow::FLOAT, false, 24, 0);
            gl.enable_vertex_attrib_array(1);
            gl.vertex_attrib_pointer_f32(1, 3, glow::FLOAT, false, 24, 12);
            gl.bind_vertex_array(None);
            gl.bind_buffer(glow::ARRAY_BUFFER, None);
            Ok(Self { vao, vbo, count: 0 })
        }
    }

    fn upload(&mut self, gl: &glow::Context, vertices: &[[f32; 6]]) {
        let bytes: Vec<u8> = vertices
            .iter()
            .flatten()
            .flat_map(|x| x.to_ne_bytes())
            .collect();
        // SAFETY: current context; `vbo` is ours; the data is a plain byte slice.
        unsafe {
            gl.bind_buffer(glow::ARRAY_BUFFER, Some(self.vbo));
            gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, &bytes, glow::STATIC_DRAW);
            gl.bind_buffer(glow::ARRAY_BUFFER, None);
        }
        self.count = i32::try_from(vertices.len()).unwrap_or(i32::MAX);
    }

    /// # Safety
    /// The context must be current and the program bound.
    unsafe fn draw(&self, gl: &glow::Context, mode: u32) {
        if self.count > 0 {
            // SAFETY: per the function's contract; `count` vertices were uploaded.
            unsafe {
                gl.bind_vertex_array(Some(self.vao));
                gl.draw_arrays(mode, 0, self.count);
            }
        }
    }
}
