//! Validation: the semantic checks of a case, each naming the field and what is allowed, and the
//! caps that keep a small file from asking for a huge run.

use crate::numbers::{count, short};
use crate::resolved::{acoustic_speed, dt};
use crate::schema::*;

impl Case {
    /// Semantic checks; returns (field, message) for the first violation.
    pub fn validate(&self) -> Result<(), (String, String)> {
        self.check_basics()?;
        self.check_shape()?;
        self.check_blocks()?;
        self.check_baffles()?;
        self.check_size()?;
        self.check_scheme()?;
        self.check_time()?;
        self.check_excitation()?;
        self.check_single_precision()?;
        self.check_output()?;
        Ok(())
    }

    /// The name, the fluid and the tank: dimensions, depth, lattice spacing.
    fn check_basics(&self) -> Result<(), (String, String)> {
        if self.name.trim().is_empty() {
            return err("name", "must not be empty".into());
        }
        pos("gravity", self.gravity, "gravitational acceleration (m/s²)")?;
        pos("tank.width", self.tank.width, "the inner tank width (m)")?;
        pos("tank.height", self.tank.height, "the inner tank height (m)")?;
        pos("fluid.depth", self.fluid.depth, "the fill depth (m)")?;
        pos("fluid.density", self.fluid.density, "the reference density (kg/m³)")?;
        if !(self.fluid.viscosity.is_finite() && self.fluid.viscosity >= 0.0) {
            return err(
                "fluid.viscosity",
                format!("{} is not allowed: must be ≥ 0 (Pa·s)", short(self.fluid.viscosity)),
            );
        }
        pos("particles.spacing", self.particles.spacing, "the particle spacing (m)")?;
        if self.fluid.depth > self.tank.height {
            return err(
                "fluid.depth",
                format!(
                    "{} m is deeper than the tank ({} m): the fill must be ≤ tank.height",
                    short(self.fluid.depth),
                    short(self.tank.height)
                ),
            );
        }
        let dx = self.particles.spacing;
        for (f, v) in
            [("tank.width", self.tank.width), ("tank.height", self.tank.height), ("fluid.depth", self.fluid.depth)]
        {
            let n = v / dx;
            if (n - n.round()).abs() > 1e-6 * n.max(1.0) || n.round() < 1.0 {
                return err(
                    f,
                    format!(
                        "{} m is not a whole number of particle spacings ({} m gives {}): choose a spacing that divides it",
                        short(v),
                        short(dx),
                        short(n)
                    ),
                );
            }
        }
        Ok(())
    }

    /// A 3-D shape's extra dimensions, and what 3-D does not offer (yet).
    fn check_shape(&self) -> Result<(), (String, String)> {
        let shape = self.tank.shape;
        if shape == TankShape::Box {
            let d = self
                .tank
                .depth_z
                .ok_or(("tank.depth_z".to_string(), "is required for shape = \"box\" (m)".to_string()))?;
            pos("tank.depth_z", d, "the inner extent along z (m)")?;
            let n = d / self.particles.spacing;
            if (n - n.round()).abs() > 1e-6 * n.max(1.0) || n.round() < 1.0 {
                return err("tank.depth_z", format!("{} m is not a whole number of particle spacings", short(d)));
            }
        } else if self.tank.depth_z.is_some() {
            return err("tank.depth_z", format!("applies to shape = \"box\" only (this tank is a {})", shape.name()));
        }
        if shape.dim() == 2 {
            if self.excitation_z.is_some() {
                return err(
                    "excitation_z",
                    "is the second horizontal component of a 3-D tank: this tank is 2-D".into(),
                );
            }
            return Ok(());
        }
        if self.scheme.kind != SchemeKind::DeltaSph {
            return err(
                "scheme.kind",
                format!(
                    "\"{}\" is 2-D only: a 3-D tank ({}) runs \"delta-sph\"",
                    self.scheme.kind.name(),
                    shape.name()
                ),
            );
        }
        if !self.tank.baffles.is_empty() {
            return err("tank.baffles", "are 2-D only: 3-D tanks have no baffles yet".into());
        }
        if !self.fluid.blocks.is_empty() {
            return err("fluid.blocks", "are 2-D only: a 3-D tank is filled to fluid.depth".into());
        }
        if !self.output.gauges.is_empty() {
            return err(
                "output.gauges",
                "are x positions of a 2-D tank: a 3-D tank takes output.gauge_points = [[x, z], …]".into(),
            );
        }
        Ok(())
    }

    /// The fluid blocks: on the lattice, inside the tank.
    fn check_blocks(&self) -> Result<(), (String, String)> {
        let dx = self.particles.spacing;
        let on_lattice = |v: f64| {
            let n = v / dx;
            (n - n.round()).abs() <= 1e-6 * n.abs().max(1.0)
        };
        for (k, b) in self.fluid.blocks.iter().enumerate() {
            let f = format!("fluid.blocks[{k}]");
            let ok = b.x[0] < b.x[1]
                && b.y[0] < b.y[1]
                && b.x[0] >= 0.0
                && b.y[0] >= 0.0
                && b.x[1] <= self.tank.width + 1e-12
                && b.y[1] <= self.tank.height + 1e-12;
            if !(b.x.iter().chain(&b.y).all(|v| v.is_finite()) && ok) {
                return err(
                    &f,
                    format!(
                        "x = {}, y = {} must be increasing pairs inside the tank (0…{}, 0…{})",
                        pair(b.x),
                        pair(b.y),
                        short(self.tank.width),
                        short(self.tank.height)
                    ),
                );
            }
            if !b.x.iter().chain(&b.y).all(|&v| on_lattice(v)) {
                return err(
                    &f,
                    format!(
                        "x = {}, y = {}: the edges must lie on the particle lattice (multiples of {} m)",
                        pair(b.x),
                        pair(b.y),
                        short(dx)
                    ),
                );
            }
        }
        Ok(())
    }

    /// The baffles: on the lattice, inside the tank.
    fn check_baffles(&self) -> Result<(), (String, String)> {
        let dx = self.particles.spacing;
        let on_lattice = |v: f64| {
            let n = v / dx;
            (n - n.round()).abs() <= 1e-6 * n.abs().max(1.0)
        };
        for (k, b) in self.tank.baffles.iter().enumerate() {
            let f = format!("tank.baffles[{k}]");
            let span = match b.attach {
                Attach::Floor | Attach::Roof => (self.tank.width, self.tank.height),
                Attach::Left | Attach::Right => (self.tank.height, self.tank.width),
            };
            if b.attach == Attach::Roof && self.tank.top == Top::Open {
                return err(
                    &format!("{f}.attach"),
                    "\"roof\" is not allowed in an open tank (tank.top = \"open\"): there is no roof to attach the plate to".into(),
                );
            }
            if !(b.thickness.is_finite() && b.thickness >= dx * (1.0 - 1e-9) && on_lattice(b.thickness)) {
                return err(
                    &f,
                    format!(
                        "thickness {} m must be a whole number (≥ 1) of spacings ({} m)",
                        short(b.thickness),
                        short(dx)
                    ),
                );
            }
            if !(b.length.is_finite() && b.length > 0.0 && b.length < span.1 && on_lattice(b.length)) {
                return err(
                    &f,
                    format!(
                        "length {} m must be a whole number of spacings, shorter than the tank across it ({} m)",
                        short(b.length),
                        short(span.1)
                    ),
                );
            }
            let (a0, a1) = (b.position - 0.5 * b.thickness, b.position + 0.5 * b.thickness);
            if !(b.position.is_finite() && a0 >= -1e-12 && a1 <= span.0 + 1e-12 && on_lattice(a0)) {
                return err(
                    &f,
                    format!(
                        "position {} m: the plate ({} … {} m) must lie inside the tank with its faces on the lattice (multiples of {} m)",
                        short(b.position),
                        short(a0),
                        short(a1),
                        short(dx)
                    ),
                );
            }
        }
        Ok(())
    }

    /// The particle count a case sets up stays under the caps (a small file asks for no huge allocation).
    fn check_size(&self) -> Result<(), (String, String)> {
        let dx = self.particles.spacing;
        // In 3-D the lattice also spans depth_z (a cylinder's diameter).
        let across = if self.tank.shape.dim() == 3 { (self.tank.depth_z() / dx).round() } else { 1.0 };
        let cells = (self.tank.width / dx).round() * (self.tank.height / dx).round() * across;
        if cells > MAX_LATTICE_CELLS {
            return err(
                "particles.spacing",
                format!(
                    "{} m gives {} lattice sites in the tank of {} × {} m, more than the limit {}",
                    short(dx),
                    count(cells),
                    short(self.tank.width),
                    short(self.tank.height),
                    count(MAX_LATTICE_CELLS)
                ),
            );
        }
        // Fluid and wall particles together lie within the tank and its wall layers.
        let layers = 2.0 * self.wall_layers().min(8) as f64;
        let across = if self.tank.shape.dim() == 3 { (self.tank.depth_z() / dx).round() + layers } else { 1.0 };
        let sites = ((self.tank.width / dx).round() + layers) * ((self.tank.height / dx).round() + layers) * across;
        if sites > MAX_PARTICLES as f64 {
            return err(
                "particles.spacing",
                format!(
                    "{} m gives up to {} fluid and wall particles, more than the limit {MAX_PARTICLES}",
                    short(dx),
                    count(sites)
                ),
            );
        }
        Ok(())
    }

    /// The scheme's parameters, and enough wall layers for the kernel's support.
    fn check_scheme(&self) -> Result<(), (String, String)> {
        let s = &self.scheme;
        let h_over_dx = self.h_over_dx();
        if !(h_over_dx.is_finite() && (1.0..=4.0).contains(&h_over_dx)) {
            return err(
                "scheme.h_over_dx",
                format!(
                    "{} is not allowed: h must be between 1 and 4 particle spacings (the paper's 2.6 dx support is 1.3)",
                    short(h_over_dx)
                ),
            );
        }
        let layers_needed = self.support_layers();
        let wall_layers = self.wall_layers();
        if wall_layers < layers_needed {
            return err(
                "tank.wall_layers",
                format!(
                    "{wall_layers} layers are too few: the support radius 2h = {:.2} dx reaches {layers_needed} layers from the fluid half a spacing inside the wall",
                    2.0 * h_over_dx
                ),
            );
        }
        if wall_layers > 8 {
            return err("tank.wall_layers", format!("{wall_layers} is not allowed: at most 8 layers"));
        }
        if !(s.alpha_pi().is_finite() && s.alpha_pi() >= 0.0) {
            return err("scheme.alpha_pi", format!("{} is not allowed: must be ≥ 0", short(s.alpha_pi())));
        }
        if !(s.beta_pi.is_finite() && s.beta_pi >= 0.0) {
            return err("scheme.beta_pi", format!("{} is not allowed: must be ≥ 0", short(s.beta_pi)));
        }
        let c = self.time.settling_damping;
        if !(c.is_finite() && c >= 0.0) {
            return err("time.settling_damping", format!("{} is not allowed: must be ≥ 0 (1/s)", short(c)));
        }
        if c > 0.0 && s.kind == SchemeKind::Ono2007 {
            return err(
                "time.settling_damping",
                "is a δ-SPH option: the paper's scheme (scheme.kind = \"ono2007\") has no settling damping".into(),
            );
        }
        if !(s.delta.is_finite() && (0.0..=1.0).contains(&s.delta)) {
            return err("scheme.delta", format!("{} is not allowed: δ must be between 0 and 1", short(s.delta)));
        }
        if let Some(c0) = s.sound_speed {
            pos("scheme.sound_speed", c0, "the speed of sound c₀ (m/s)")?;
        }
        if !(s.wall_viscosity.is_finite() && (0.0..=1.0).contains(&s.wall_viscosity)) {
            return err(
                "scheme.wall_viscosity",
                format!("{} is not allowed: the wall factor of the viscosity lies in [0, 1]", short(s.wall_viscosity)),
            );
        }
        if !(s.eta.is_finite() && s.eta >= 0.0) {
            return err("scheme.eta", format!("{} is not allowed: must be ≥ 0", short(s.eta)));
        }
        pos("scheme.phi_factor", s.phi_factor, "φ/h")?;
        pos("scheme.b", s.b, "the EOS coefficient B (Pa)")?;
        if !(1..=15).contains(&s.gamma) {
            return err("scheme.gamma", format!("{} is not allowed: γ must be an integer from 1 to 15", s.gamma));
        }
        if !(s.free_surface_beta.is_finite() && s.free_surface_beta > 0.0 && s.free_surface_beta <= 1.0) {
            return err(
                "scheme.free_surface_beta",
                format!("{} is not allowed: β must lie in (0, 1]", short(s.free_surface_beta)),
            );
        }
        let band = s.density_band;
        if !(band[0].is_finite() && band[1].is_finite() && band[0] >= 0.0 && band[0] < 1.0 && band[1] > 1.0) {
            return err(
                "scheme.density_band",
                format!("{} is not allowed: [min, max] with 0 ≤ min < 1 < max", pair(band)),
            );
        }
        Ok(())
    }

    /// The time step, settling, gravity ramp and the number of steps.
    fn check_time(&self) -> Result<(), (String, String)> {
        let t = &self.time;
        // Before the step count: an interval below the CFL step would set dt to it.
        let interval = self.output.timeseries_interval;
        pos("output.timeseries_interval", interval, "the output interval (s)")?;
        let limit = crate::resolved::cfl_limit(self);
        if matches!(self.time.dt, TimeStep::Rule(TimeStepRule::Cfl)) && interval < limit * (1.0 - 1e-9) {
            return err(
                "output.timeseries_interval",
                format!(
                    "{} s is shorter than the time step dt = \"cfl\" allows ({} s): the step would shrink to the interval; give an interval of at least that",
                    short(interval),
                    short(limit)
                ),
            );
        }
        match t.dt {
            TimeStep::Fixed(dt) => pos("time.dt", dt, "the time step (s)")?,
            TimeStep::Rule(TimeStepRule::Cfl) => {
                if !(t.cfl.is_finite() && t.cfl > 0.0 && t.cfl <= 1.0) {
                    return err(
                        "time.cfl",
                        format!("{} is not allowed: the Courant number must lie in (0, 1]", short(t.cfl)),
                    );
                }
            }
        }
        pos("time.end", t.end, "the end time (s)")?;
        if !(t.settling.is_finite() && t.settling >= 0.0) {
            return err("time.settling", format!("{} is not allowed: must be ≥ 0 s", short(t.settling)));
        }
        if !(t.gravity_ramp.is_finite() && t.gravity_ramp >= 0.0 && t.gravity_ramp <= t.settling.max(0.0)) {
            return err(
                "time.gravity_ramp",
                format!(
                    "{} is not allowed: must be ≥ 0 s and end within the settling time ({} s)",
                    short(t.gravity_ramp),
                    short(t.settling)
                ),
            );
        }
        let dt = dt(self);
        let steps = (t.end / dt).round();
        if steps < 1.0 {
            return err(
                "time.end",
                format!("{} s at dt = {} s is 0 steps: the run would compute nothing", short(t.end), short(dt)),
            );
        }
        if steps > MAX_STEPS {
            return err(
                "time.end",
                format!(
                    "{} s at dt = {} s is {} steps, more than the limit {}",
                    short(t.end),
                    short(dt),
                    count(steps),
                    count(MAX_STEPS)
                ),
            );
        }
        Ok(())
    }

    /// The excitation: a sinusoid's amplitude and frequency, a record's file, format and start.
    fn check_excitation(&self) -> Result<(), (String, String)> {
        for (prefix, e) in self.excitations() {
            self.check_axis(prefix, e)?;
        }
        Ok(())
    }

    /// One component of the excitation, its fields named under `prefix`.
    fn check_axis(&self, prefix: &str, e: &Excitation) -> Result<(), (String, String)> {
        // The field as written, checked for every kind: a start of NaN, ∞ or before t = 0 is
        // never meant (when it applies: `Excitation::start_time`).
        if let Some(start) = e.start
            && !(start.is_finite() && start >= 0.0)
        {
            return err(
                &format!("{prefix}.start"),
                format!("{} is not allowed: must be a finite time ≥ 0 s", short(start)),
            );
        }
        match e.kind {
            // Amplitude and frequency may stay in the file: `--set excitation.kind=none` then
            // switches the shaking off without editing it.
            ExcitationKind::None => {}
            ExcitationKind::Sinusoid => {
                let a = e
                    .amplitude
                    .ok_or((format!("{prefix}.amplitude"), "is required for kind = \"sinusoid\" (m)".to_string()))?;
                let w = e
                    .omega
                    .ok_or((format!("{prefix}.omega"), "is required for kind = \"sinusoid\" (rad/s)".to_string()))?;
                if !a.is_finite() {
                    return err(
                        &format!("{prefix}.amplitude"),
                        format!("{} is not allowed: must be finite (m)", short(a)),
                    );
                }
                pos(&format!("{prefix}.omega"), w, "the angular frequency (rad/s)")?;
                if let Some(d) = e.duration {
                    pos(&format!("{prefix}.duration"), d, "how long the sinusoid shakes (s)")?;
                }
            }
            ExcitationKind::Record => {
                if e.file.as_deref().is_none_or(|f| f.trim().is_empty()) {
                    return err(&format!("{prefix}.file"), "is required for kind = \"record\": the record file".into());
                }
                if e.format.is_none() {
                    return err(
                        &format!("{prefix}.format"),
                        "is required for kind = \"record\": \"csv\", \"at2\" or \"knet\"".into(),
                    );
                }
                if let Some(s) = e.scale
                    && !s.is_finite()
                {
                    return err(&format!("{prefix}.scale"), format!("{} is not allowed: must be finite", short(s)));
                }
                if e.format != Some(RecordFileFormat::Csv) && (e.column.is_some() || e.units.is_some()) {
                    return err(
                        &format!("{prefix}.units"),
                        "column and units apply to CSV records only (AT2 and K-NET files state their units)".into(),
                    );
                }
            }
        }
        Ok(())
    }

    /// The output intervals, smoothing, time window and wave strip.
    fn check_output(&self) -> Result<(), (String, String)> {
        let dx = self.particles.spacing;
        let dt = dt(self);
        let o = &self.output;
        if o.directory.trim().is_empty() {
            return err("output.directory", "must not be empty".into());
        }
        pos("output.timeseries_interval", o.timeseries_interval, "the output interval (s)")?;
        if o.timeseries_interval < dt * (1.0 - 1e-9) {
            return err(
                "output.timeseries_interval",
                format!("{} s is shorter than one time step ({} s)", short(o.timeseries_interval), short(dt)),
            );
        }
        if !(o.snapshot_interval.is_finite() && o.snapshot_interval >= 0.0) {
            return err(
                "output.snapshot_interval",
                format!("{} is not allowed: must be ≥ 0 s (0: no snapshots)", short(o.snapshot_interval)),
            );
        }
        if o.snapshot_interval > 0.0 && o.snapshot_interval < dt * (1.0 - 1e-9) {
            return err(
                "output.snapshot_interval",
                format!("{} s is shorter than one time step ({} s)", short(o.snapshot_interval), short(dt)),
            );
        }
        if !(o.pressure_smoothing.is_finite() && (0.0..=1.0).contains(&o.pressure_smoothing)) {
            return err(
                "output.pressure_smoothing",
                format!("{} is not allowed: ε must lie in [0, 1]", short(o.pressure_smoothing)),
            );
        }
        if o.time_window > 10_000 {
            return err("output.time_window", format!("{} is not allowed: at most 10000 steps", o.time_window));
        }
        if let Some(x) = o.gauges.iter().find(|x| !(x.is_finite() && **x > 0.0 && **x < self.tank.width)) {
            return err(
                "output.gauges",
                format!("{} is not allowed: a gauge lies inside the tank, 0 < x < tank.width", short(*x)),
            );
        }
        if let Some(g) = o.gauge_points.iter().find(|g| !self.inside_plan(g[0], g[1])) {
            return err(
                "output.gauge_points",
                format!("{} is not allowed: a gauge lies inside the 3-D tank's plan (x, z)", pair(*g)),
            );
        }
        if o.gauges.len() + o.gauge_points.len() > 64 {
            return err("output.gauges", format!("{} gauges are too many: at most 64", o.gauges.len()));
        }
        if o.wave_strip < 1 || (o.wave_strip as f64) * dx * 2.0 > self.tank.width {
            return err(
                "output.wave_strip",
                format!("{} is not allowed: from 1 spacing to half the tank width", o.wave_strip),
            );
        }
        Ok(())
    }

    /// The solver computes in f32: every input and the derived quantities it uses must be finite
    /// and (when not zero) normal numbers there, or they turn into 0 or ∞ on the device.
    fn check_single_precision(&self) -> Result<(), (String, String)> {
        let dx = self.particles.spacing;
        let p_max = self.scheme.b * self.scheme.density_band[1].max(1.0).powi(self.scheme.gamma as i32);
        let values = [
            ("gravity", self.gravity),
            ("tank.width", self.tank.width),
            ("tank.height", self.tank.height),
            ("fluid.depth", self.fluid.depth),
            ("fluid.density", self.fluid.density),
            ("fluid.viscosity", self.fluid.viscosity),
            ("particles.spacing", dx),
            ("scheme.alpha_pi", self.scheme.alpha_pi()),
            ("scheme.beta_pi", self.scheme.beta_pi),
            ("scheme.eta", self.scheme.eta),
            ("scheme.b", self.scheme.b),
            ("scheme.b", p_max),
            ("fluid.density", self.scheme.b / self.fluid.density),
            ("fluid.density", self.fluid.density * dx * dx),
            ("scheme.b", acoustic_speed(self) * acoustic_speed(self)),
            ("time.dt", dt(self)),
            ("excitation.amplitude", self.excitation.amplitude.unwrap_or(0.0)),
            // The frequency on its own first: an overflowing ω is ω's fault, not the amplitude's.
            ("excitation.omega", self.excitation.omega.unwrap_or(0.0)),
            ("excitation.omega", self.excitation.omega.unwrap_or(0.0).powi(2)),
            (
                "excitation.amplitude",
                self.excitation.amplitude.unwrap_or(0.0) * self.excitation.omega.unwrap_or(0.0).powi(2),
            ),
            ("excitation.scale", self.excitation.scale.unwrap_or(1.0)),
            // Terms the solver switches off where they vanish or overflow in f32.
            ("scheme.phi_factor", self.scheme.phi_factor * self.h_over_dx() * dx),
            ("scheme.phi_factor", (self.scheme.phi_factor * self.h_over_dx() * dx).powi(2)),
            ("scheme.free_surface_beta", self.scheme.free_surface_beta),
            ("scheme.free_surface_beta", self.scheme.free_surface_beta * self.fluid.density),
        ];
        for (field, v) in values {
            if !f32_representable(v) {
                return Err((
                    field.to_string(),
                    format!(
                        "{} (or a quantity derived from it, {}) is not allowed: the solver computes in single precision, where it would be 0 or ∞ (allowed magnitudes {} … {})",
                        self.value_of(field),
                        short(v),
                        short(f32::MIN_POSITIVE as f64),
                        short(f32::MAX as f64)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The value of a field named in a single-precision error.
    fn value_of(&self, field: &str) -> String {
        match field {
            "gravity" => short(self.gravity),
            "tank.width" => short(self.tank.width),
            "tank.height" => short(self.tank.height),
            "fluid.depth" => short(self.fluid.depth),
            "fluid.density" => short(self.fluid.density),
            "fluid.viscosity" => short(self.fluid.viscosity),
            "particles.spacing" => short(self.particles.spacing),
            "scheme.alpha_pi" => short(self.scheme.alpha_pi()),
            "scheme.beta_pi" => short(self.scheme.beta_pi),
            "scheme.eta" => short(self.scheme.eta),
            "scheme.b" => short(self.scheme.b),
            "scheme.phi_factor" => short(self.scheme.phi_factor),
            "scheme.free_surface_beta" => short(self.scheme.free_surface_beta),
            "time.dt" => short(dt(self)),
            "excitation.amplitude" => self.excitation.amplitude.map_or("none".into(), short),
            "excitation.omega" => self.excitation.omega.map_or("none".into(), short),
            "excitation.scale" => self.excitation.scale.map_or("none".into(), short),
            _ => String::new(),
        }
    }
}

/// Upper bound on lattice sites in a tank: a small file must not ask for a huge allocation.
pub const MAX_LATTICE_CELLS: f64 = 64.0e6;
/// Upper bound on fluid and wall particles together (the wall layers count too).
pub const MAX_PARTICLES: usize = 64_000_000;
/// Upper bound on the size of a case file, bytes.
pub const MAX_CASE_BYTES: u64 = 16 << 20;

pub use crate::numbers::f32_representable;

/// Upper bound on the number of steps of one run.
pub const MAX_STEPS: f64 = 1.0e9;

/// A (field, message) refusal.
fn err(f: &str, m: String) -> Result<(), (String, String)> {
    Err((f.to_string(), m))
}

/// `v` must be a positive finite number.
fn pos(f: &str, v: f64, what: &str) -> Result<(), (String, String)> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err((f.to_string(), format!("{} is not allowed: {what} must be a positive finite number", short(v))))
    }
}

/// A pair of values, as a message gives them: `[0.1, 0.5]`.
fn pair(v: [f64; 2]) -> String {
    format!("[{}, {}]", short(v[0]), short(v[1]))
}
