//! The case file's schema: every table and field with its default (docs/case-format.md, field by
//! field). Unknown keys are rejected.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// A whole case, as read from TOML. Field by field in `docs/case-format.md`.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub name: String,
    #[serde(default = "default_gravity")]
    pub gravity: f64,
    pub tank: Tank,
    pub fluid: Fluid,
    pub particles: Particles,
    #[serde(default)]
    pub scheme: Scheme,
    pub time: Time,
    /// The shaking along x (horizontal).
    #[serde(default)]
    pub excitation: Excitation,
    /// The vertical shaking (along y, up), in the same form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub excitation_y: Option<Excitation>,
    /// 3-D: the second horizontal component (along z), in the same form.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub excitation_z: Option<Excitation>,
    #[serde(default)]
    pub output: Output,
}

fn default_gravity() -> f64 {
    9.8
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Top {
    /// A fixed roof of wall particles at the tank height.
    Roof,
    /// No roof; the computational domain extends above the tank.
    Open,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Tank {
    /// 2-D rectangle (the default), 3-D box or vertical cylinder (docs/tanks-3d.md).
    #[serde(default)]
    pub shape: TankShape,
    /// Inner width along x, m (a cylinder: its inner diameter, also spelled `diameter`).
    #[serde(alias = "diameter")]
    pub width: f64,
    /// 3-D box: the inner extent along z, m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_z: Option<f64>,
    /// Inner height, m.
    pub height: f64,
    pub top: Top,
    /// Layers of fixed wall particles outside the inner faces (default: `Case::wall_layers`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_layers: Option<u32>,
    /// Internal plates of wall particles, attached to a wall, the floor or the roof.
    #[serde(default)]
    pub baffles: Vec<Baffle>,
}

/// The tank's shape. y is up in every shape; a 3-D tank's horizontal plane is x–z.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TankShape {
    /// 2-D: the paper's rectangular strip (per unit width).
    #[default]
    Rectangle = 0,
    /// 3-D: a rectangular box, width × depth_z × height.
    Box = 1,
    /// 3-D: an upright circular cylinder of diameter `width`, its axis at x = z = width/2.
    Cylinder = 2,
}

impl TankShape {
    /// The number of space dimensions of the shape.
    pub fn dim(self) -> usize {
        if self == TankShape::Rectangle { 2 } else { 3 }
    }

    pub fn name(self) -> &'static str {
        match self {
            TankShape::Rectangle => "rectangle",
            TankShape::Box => "box",
            TankShape::Cylinder => "cylinder",
        }
    }
}

impl Tank {
    /// The inner extent along z: a box's depth_z, a cylinder's diameter, 0 in 2-D.
    pub fn depth_z(&self) -> f64 {
        match self.shape {
            TankShape::Rectangle => 0.0,
            TankShape::Box => self.depth_z.unwrap_or(0.0),
            TankShape::Cylinder => self.width,
        }
    }

    /// A cylinder's inner radius (half the width otherwise).
    pub fn radius(&self) -> f64 {
        0.5 * self.width
    }
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum Attach {
    Floor,
    Roof,
    Left,
    Right,
}

/// A plate: vertical when attached to the floor or roof, horizontal when attached to a side wall.
#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Baffle {
    pub attach: Attach,
    /// Centre line of the plate: x for floor and roof plates, y for side-wall plates, m.
    pub position: f64,
    /// How far the plate reaches from the surface it is attached to, m.
    pub length: f64,
    /// Plate thickness, m (a whole number of spacings).
    pub thickness: f64,
}

impl Baffle {
    /// The plate as a rectangle [x0, x1] × [y0, y1] in the tank frame.
    pub fn rect(&self, tank: &Tank) -> [f64; 4] {
        let (a, b) = (self.position - 0.5 * self.thickness, self.position + 0.5 * self.thickness);
        match self.attach {
            Attach::Floor => [a, b, 0.0, self.length],
            Attach::Roof => [a, b, tank.height - self.length, tank.height],
            Attach::Left => [0.0, self.length, a, b],
            Attach::Right => [tank.width - self.length, tank.width, a, b],
        }
    }
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Still-water depth (fill), m.
    pub depth: f64,
    /// Reference density ρ0, kg/m³.
    pub density: f64,
    /// Dynamic viscosity μ, Pa·s.
    pub viscosity: f64,
    /// Rectangles of fluid, each `{ x = [x0, x1], y = [y0, y1] }` in m; when absent, one block
    /// fills the tank to `depth`.
    #[serde(default)]
    pub blocks: Vec<FluidBlock>,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    pub x: [f64; 2],
    pub y: [f64; 2],
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Particles {
    /// Initial lattice spacing dx, m.
    pub spacing: f64,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum SchemeKind {
    /// The paper's scheme (docs/scheme.md).
    Ono2007,
    /// Weakly-compressible δ-SPH with Adami walls (docs/delta-sph.md).
    #[serde(rename = "delta-sph")]
    DeltaSph,
}

/// δ-SPH's default h/dx in 2-D: with h = 2.5 dx the free sloshing of the paper's tank decays at
/// ζ = 0.14 % over 25 s (0.24 % with 2 dx; over the first 5 s 0.10 %, against 0.74 % with the
/// earlier 1.5 dx and artificial viscosity) and the contact-line spikes at dx/4 are gone
/// (docs/validation.md, "The smoothing length, δ-SPH").
pub const DELTA_SPH_H_OVER_DX_2D: f64 = 2.5;
/// δ-SPH's default h/dx in 3-D: 2 dx, where 2.5 dx would cost about twice as much a step (the
/// neighbours grow with (h/dx)³).
pub const DELTA_SPH_H_OVER_DX_3D: f64 = 2.0;

impl SchemeKind {
    /// h/dx when the case does not set it, in `dim` dimensions: the paper's 1.3; for δ-SPH the
    /// values of the study in docs/validation.md.
    pub fn default_h_over_dx(self, dim: usize) -> f64 {
        match self {
            SchemeKind::Ono2007 => 1.3,
            SchemeKind::DeltaSph if dim == 2 => DELTA_SPH_H_OVER_DX_2D,
            SchemeKind::DeltaSph => DELTA_SPH_H_OVER_DX_3D,
        }
    }

    /// α of the artificial viscosity when the case does not set it: the paper's 0.01 (eq 10);
    /// none for δ-SPH, whose density diffusion keeps it stable (docs/delta-sph.md, "Dissipation").
    pub fn default_alpha_pi(self) -> f64 {
        match self {
            SchemeKind::Ono2007 => 0.01,
            SchemeKind::DeltaSph => 0.0,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            SchemeKind::Ono2007 => "ono2007",
            SchemeKind::DeltaSph => "delta-sph",
        }
    }
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum NegativePressure {
    /// p = max(p, 0): the stable default (docs/scheme.md).
    Clamp,
    /// The paper read literally: negative pressures act.
    Keep,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Scheme {
    #[serde(default = "d_kind")]
    pub kind: SchemeKind,
    /// Smoothing length over spacing; the support radius is 2h (default: per kind).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h_over_dx: Option<f64>,
    /// α of the artificial viscosity (default: per kind, `Scheme::alpha_pi`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha_pi: Option<f64>,
    #[serde(default)]
    pub beta_pi: f64,
    /// η of eq (17): c = η √(200 g H).
    #[serde(default = "d_eta")]
    pub eta: f64,
    /// φ = phi_factor · h of eq (11).
    #[serde(default = "d_phi_factor")]
    pub phi_factor: f64,
    /// B of eq (18), Pa.
    #[serde(default = "d_b")]
    pub b: f64,
    /// γ of eq (18), an integer (the power is computed by multiplication).
    #[serde(default = "d_gamma")]
    pub gamma: u32,
    /// β of eq (20).
    #[serde(default = "d_beta")]
    pub free_surface_beta: f64,
    #[serde(default = "d_negative_pressure")]
    pub negative_pressure: NegativePressure,
    /// [min, max] of ρ/ρ0 (after the free-surface reset): a particle outside stops the run.
    #[serde(default = "d_density_band")]
    pub density_band: [f64; 2],
    /// δ-SPH: δ of the density diffusion.
    #[serde(default = "d_delta")]
    pub delta: f64,
    /// δ-SPH: the speed of sound c₀, m/s (default 10 √(g H), H the fluid depth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sound_speed: Option<f64>,
    /// δ-SPH: the factor of the artificial viscosity between fluid and wall particles (1: as
    /// between fluid particles; 0, the default: the walls exert no viscous traction, free slip),
    /// as DualSPHysics' ViscoBoundFactor.
    #[serde(default = "d_wall_viscosity")]
    pub wall_viscosity: f64,
}

fn d_wall_viscosity() -> f64 {
    0.0
}

fn d_delta() -> f64 {
    0.1
}

impl Scheme {
    /// α of the artificial viscosity: the case's, or the kind's default.
    pub fn alpha_pi(&self) -> f64 {
        self.alpha_pi.unwrap_or(self.kind.default_alpha_pi())
    }
}

fn d_density_band() -> [f64; 2] {
    [0.0, 1.5]
}

fn d_kind() -> SchemeKind {
    SchemeKind::Ono2007
}
fn d_eta() -> f64 {
    0.1
}
fn d_phi_factor() -> f64 {
    0.1
}
fn d_b() -> f64 {
    1.013e5
}
fn d_gamma() -> u32 {
    7
}
fn d_beta() -> f64 {
    0.95
}
fn d_negative_pressure() -> NegativePressure {
    NegativePressure::Clamp
}

impl Default for Scheme {
    fn default() -> Self {
        Scheme {
            kind: d_kind(),
            h_over_dx: None,
            alpha_pi: None,
            beta_pi: 0.0,
            eta: d_eta(),
            phi_factor: d_phi_factor(),
            b: d_b(),
            gamma: d_gamma(),
            free_surface_beta: d_beta(),
            negative_pressure: d_negative_pressure(),
            density_band: d_density_band(),
            delta: d_delta(),
            wall_viscosity: d_wall_viscosity(),
            sound_speed: None,
        }
    }
}

/// The time step: a number of seconds, or `"cfl"` for dt = cfl · h / c₀ (c₀ = √(γB/ρ0)).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(untagged)]
pub enum TimeStep {
    Fixed(f64),
    Rule(TimeStepRule),
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum TimeStepRule {
    Cfl,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Time {
    pub dt: TimeStep,
    /// Courant number for `dt = "cfl"`.
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// End time, s.
    pub end: f64,
    /// Gravity-only settling before the excitation starts, s.
    #[serde(default)]
    pub settling: f64,
    /// Seconds over which gravity rises smoothly from 0 at the start (0: full gravity at once).
    #[serde(default)]
    pub gravity_ramp: f64,
    /// δ-SPH: a damping −c·v, c in 1/s, on the fluid during the settling only, which removes
    /// the start-up ringing of the column (docs/delta-sph.md); 0: none.
    #[serde(default)]
    pub settling_damping: f64,
}

fn d_cfl() -> f64 {
    0.25
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq, Default)]
#[serde(rename_all = "lowercase")]
pub enum ExcitationKind {
    #[default]
    None,
    /// Tank displacement X = A sin(ω (t − t_s)); inertial force A ω² sin(ω (t − t_s)).
    Sinusoid,
    /// A recorded ground acceleration from a file.
    Record,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum RecordFileFormat {
    /// `time, acc…` with a header line.
    Csv,
    /// PEER NGA strong-motion `.AT2`.
    At2,
    /// K-NET / KiK-net ASCII.
    Knet,
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
pub enum RecordUnits {
    #[serde(rename = "m/s2")]
    Ms2,
    #[serde(rename = "g")]
    G,
    #[serde(rename = "gal")]
    Gal,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Excitation {
    #[serde(default)]
    pub kind: ExcitationKind,
    /// Displacement amplitude A, m.
    pub amplitude: Option<f64>,
    /// Angular frequency ω, rad/s.
    pub omega: Option<f64>,
    /// Sinusoid: how long it shakes, s (default: to the end); after it the liquid sloshes
    /// freely (a free-decay test after N cycles).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Record file (relative paths are relative to the case file).
    pub file: Option<String>,
    pub format: Option<RecordFileFormat>,
    /// CSV: the acceleration column, by header name or 1-based number (default: the second).
    pub column: Option<String>,
    /// CSV: "m/s2", "g" or "gal" (AT2 and K-NET files state theirs).
    pub units: Option<RecordUnits>,
    /// Multiplies the record.
    pub scale: Option<f64>,
    /// Case time at which the record's t = 0 is applied, s (default: time.settling).
    pub start: Option<f64>,
}

#[derive(Clone, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Output {
    #[serde(default = "d_directory")]
    pub directory: String,
    /// Seconds between rows of timeseries.csv and wall_pressure.csv.
    #[serde(default = "d_ts_interval")]
    pub timeseries_interval: f64,
    /// Seconds between particle snapshots; 0 writes none.
    #[serde(default = "d_snap_interval")]
    pub snapshot_interval: f64,
    /// ε of eq (23), output smoothing only.
    #[serde(default = "d_epsilon")]
    pub pressure_smoothing: f64,
    /// Half width, in steps, of the centred rectangular time window.
    #[serde(default = "d_window")]
    pub time_window: u32,
    /// Width of the strip next to each side wall used for the wave height, in spacings.
    #[serde(default = "d_strip")]
    pub wave_strip: u32,
    /// Also write the snapshots as VTK (.vtu files and .pvd collections) for ParaView.
    #[serde(default = "d_vtk")]
    pub vtk: bool,
    /// Steps between checkpoints (`checkpoint.bin`); 0: only on Ctrl-C / SIGTERM.
    #[serde(default)]
    pub checkpoint_every: u64,
    /// Wave gauges besides the two at the side walls: x of each vertical line, m (gauges.csv).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gauges: Vec<f64>,
    /// 3-D: wave gauges besides the two at the walls: (x, z) of each vertical line, m.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gauge_points: Vec<[f64; 2]>,
}

fn d_vtk() -> bool {
    true
}

fn d_directory() -> String {
    "runs/case".into()
}
fn d_ts_interval() -> f64 {
    0.01
}
fn d_snap_interval() -> f64 {
    0.5
}
fn d_epsilon() -> f64 {
    0.5
}
fn d_window() -> u32 {
    20
}
fn d_strip() -> u32 {
    2
}

impl Default for Output {
    fn default() -> Self {
        Output {
            directory: d_directory(),
            timeseries_interval: d_ts_interval(),
            snapshot_interval: d_snap_interval(),
            pressure_smoothing: d_epsilon(),
            time_window: d_window(),
            wave_strip: d_strip(),
            vtk: d_vtk(),
            checkpoint_every: 0,
            gauges: Vec::new(),
            gauge_points: Vec::new(),
        }
    }
}

impl Case {
    /// The excitation's components with the table each is read from: x, then the vertical
    /// (`excitation_y`) and the second horizontal (`excitation_z`) where given.
    pub fn excitations(&self) -> Vec<(&'static str, &Excitation)> {
        let mut v = vec![("excitation", &self.excitation)];
        v.extend(self.excitation_y.as_ref().map(|e| ("excitation_y", e)));
        v.extend(self.excitation_z.as_ref().map(|e| ("excitation_z", e)));
        v
    }

    /// The component that shakes first (its table's name, the table and its start, s); None
    /// when no component shakes. Ties go to x, then y, then z.
    pub fn first_shaking(&self) -> Option<(&'static str, &Excitation, f64)> {
        self.excitations()
            .into_iter()
            .filter(|(_, e)| e.kind != ExcitationKind::None)
            .map(|(prefix, e)| (prefix, e, e.start_time(&self.time)))
            .fold(None, |first, c| match first {
                Some(f) if f.2 <= c.2 => Some(f),
                _ => Some(c),
            })
    }
}

impl Excitation {
    /// When this component starts to shake, s: a record's `start` (default: the end of the
    /// settling); a sinusoid starts at the end of the settling. The one statement of the rule,
    /// for x, y and z alike (the forcing, the resolved start, the warnings read it here).
    pub fn start_time(&self, time: &Time) -> f64 {
        match self.kind {
            ExcitationKind::Record => self.start.unwrap_or(time.settling),
            ExcitationKind::None | ExcitationKind::Sinusoid => time.settling,
        }
    }

    /// Reads the record file this excitation names, in its format and units (for a record case).
    pub fn read_record(&self) -> Result<crate::records::Record, crate::records::RecordError> {
        use crate::records::{Record, RecordFormat, Units};
        let format = match self.format.unwrap_or(RecordFileFormat::Csv) {
            RecordFileFormat::Csv => RecordFormat::Csv,
            RecordFileFormat::At2 => RecordFormat::At2,
            RecordFileFormat::Knet => RecordFormat::Knet,
        };
        let units = match self.units.unwrap_or(RecordUnits::Ms2) {
            RecordUnits::Ms2 => Units::MetresPerSecond2,
            RecordUnits::G => Units::G,
            RecordUnits::Gal => Units::Gal,
        };
        Record::read(Path::new(self.file.as_deref().unwrap_or("")), format, self.column.as_deref(), units)
    }
}

impl Case {
    /// The wall layers: the case's, or by default in 3-D the layers the support reaches
    /// (`support_layers`), in 2-D one more, ⌈2h/dx⌉ (the margin the 2-D results were validated
    /// with; in 3-D the outer layer is 8–20 % of the particles and changed no result
    /// by more than 0.013 %: docs/validation.md, "3-D: the wall layers the support reaches").
    pub fn wall_layers(&self) -> u32 {
        let margin = u32::from(self.tank.shape.dim() == 2);
        self.tank.wall_layers.unwrap_or(self.support_layers() + margin)
    }

    /// The case with the defaults that depend on the build written out (h/dx, α, the wall
    /// layers): what a checkpoint keeps, so that a resumed run is the run that was started.
    pub fn pinned(&self) -> Case {
        let mut c = self.clone();
        c.scheme.h_over_dx = Some(self.h_over_dx());
        c.scheme.alpha_pi = Some(self.scheme.alpha_pi());
        c.tank.wall_layers = Some(self.wall_layers());
        c
    }

    /// h/dx: the case's, or its scheme kind's default for the tank's dimensions.
    pub fn h_over_dx(&self) -> f64 {
        let s = &self.scheme;
        s.h_over_dx.unwrap_or(s.kind.default_h_over_dx(self.tank.shape.dim()))
    }

    /// The wall layers the kernel's support reaches, ⌈2h/dx − 1⌉: the fewest a tank may have.
    /// The fluid's first lattice layer lies half a spacing inside the wall face and wall layer k
    /// half a spacing less than k outside it, k spacings from that fluid; the support 2h reaches
    /// the layers closer than 2h.
    pub fn support_layers(&self) -> u32 {
        (2.0 * self.h_over_dx() - 1.0 - 1e-9).ceil() as u32
    }

    /// Whether (x, z) lies strictly inside a 3-D tank's plan.
    pub fn inside_plan(&self, x: f64, z: f64) -> bool {
        let t = &self.tank;
        let r = t.radius();
        match t.shape {
            TankShape::Rectangle => false,
            TankShape::Box => x > 0.0 && x < t.width && z > 0.0 && z < t.depth_z(),
            TankShape::Cylinder => (x - r).powi(2) + (z - r).powi(2) < r * r,
        }
    }
}
