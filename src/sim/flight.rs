//! Ball flight through air, and where it lands.
//!
//! The aerodynamics are those of A. M. Nathan's baseball trajectory calculator (3-D version,
//! baseball.physics.illinois.edu; the model behind his analyses of Statcast and TrackMan fly
//! balls, e.g. "Going Deep on Goin' Deep", The Hardball Times, 2016), in SI units. With
//! k = ½ρA/m, spin ω (rad/s) and spin factor S = r|ω|/|v|:
//!
//! ```text
//! a = g − k C_D |v| v + k (C_L/|ω|) |v| (ω × v)
//! C_D = 0.3008 + 0.0292 · |ω| / (1000 rpm)              spin-dependent drag
//! C_L = 1.120 S / (0.583 + 2.333 S)                       Magnus lift, saturating in S
//! dω/dt = −ω |v| / (τ v_ref),  τ = 30 s, v_ref = 44.7 m/s  spin decay, faster for faster balls
//! ```
//!
//! (the decay law is Nathan's "The Effect of Spin-Down on the Flight of a Baseball", 2008: the
//! torque of the lift force, so that the time constant scales as 1/v; τ = 30 s at 100 mph is the
//! calculator's default). Air density comes from temperature, pressure, humidity and elevation
//! by the calculator's formula; its defaults (21.1 °C = 70 °F, 1013.25 hPa, 50 %, 4.6 m) give
//! 1.194 kg/m³. Once the ball can touch nothing but the ground its flight is this ODE, integrated
//! by Dormand–Prince 5(4) with error control ([`fly_adaptive`]; classical RK4 at a fixed step,
//! [`fly_to_ground`], is kept as its check) until the ball's lowest point reaches z = 0; the
//! touchdown is solved for within the last step.
//!
//! Scoring ([`Field`]): the field direction is a horizontal unit vector from the tee (home plate).
//! The flight distance is the landing point's displacement from the tee projected on the field
//! direction, floored at 0 m. A ball is fair when it lands within ±45° of the field direction; a
//! foul ball still scores its projection (which shrinks as cos of its spray angle), so the score is
//! continuous in the swing. A miss (no bat contact) scores 0.

use nalgebra::{Vector2, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Result, Within, check_range};

/// Standard gravity (m/s²), along −Z.
pub const GRAVITY: f64 = 9.81;
/// One revolution per minute in rad/s.
pub const RPM: f64 = std::f64::consts::TAU / 60.0;
/// Metres per foot.
pub const FOOT: f64 = 0.3048;

/// The air the ball flies through.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Atmosphere {
    /// Temperature (°C). Default 21.1 (70 °F).
    pub temperature_c: f64,
    /// Barometric pressure at sea level (hPa). Default 1013.25.
    pub pressure_hpa: f64,
    /// Relative humidity (%). Default 50.
    pub relative_humidity: f64,
    /// Elevation of the field above sea level (m). Default 4.6 (15 ft).
    pub elevation_m: f64,
}

impl Default for Atmosphere {
    fn default() -> Self {
        Self {
            temperature_c: 21.1,
            pressure_hpa: 1013.25,
            relative_humidity: 50.0,
            elevation_m: 4.6,
        }
    }
}

impl Atmosphere {
    /// Checks the fields, naming the bad one relative to this struct.
    pub fn validate(&self) -> Result<()> {
        check_range("temperature_c", self.temperature_c, -50.0, 60.0)?;
        check_range("pressure_hpa", self.pressure_hpa, 500.0, 1100.0)?;
        check_range("relative_humidity", self.relative_humidity, 0.0, 100.0)?;
        check_range("elevation_m", self.elevation_m, -500.0, 5000.0)
    }

    /// Air density (kg/m³), by the trajectory calculator's formula: the dry-air density at the
    /// pressure reduced for elevation, less the water vapour's partial pressure.
    pub fn density(&self) -> f64 {
        let t = self.temperature_c;
        // Saturation vapour pressure (mm Hg).
        let svp = 4.5841 * ((18.687 - t / 234.5) * t / (257.14 + t)).exp();
        let pressure_mmhg = self.pressure_hpa * 760.0 / 1013.25;
        let beta = 1.217e-4; // 1/m
        1.2929
            * (273.0 / (t + 273.0))
            * (pressure_mmhg * (-beta * self.elevation_m).exp()
                - 0.3783 * self.relative_humidity * svp / 100.0)
            / 760.0
    }
}

/// The aerodynamic model of the ball.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Aerodynamics {
    /// Whether drag acts at all. Default true.
    pub drag: bool,
    /// Whether the Magnus lift acts. Default true.
    pub lift: bool,
    /// The air.
    pub atmosphere: Atmosphere,
    /// Drag coefficient without spin. Default 0.3008.
    pub cd0: f64,
    /// Drag coefficient added per 1000 rpm of spin. Default 0.0292.
    pub cd_spin: f64,
    /// C_L = cl2 S / (cl0 + cl1 S): cl0. Default 0.583.
    pub cl0: f64,
    /// cl1. Default 2.333.
    pub cl1: f64,
    /// cl2. Default 1.120.
    pub cl2: f64,
    /// Spin decay time at [`Self::spin_decay_speed`] (s). Default 30.
    pub spin_decay_time: f64,
    /// Speed at which the spin decays with [`Self::spin_decay_time`] (m/s). Default 44.7 (100 mph).
    pub spin_decay_speed: f64,
}

impl Default for Aerodynamics {
    fn default() -> Self {
        Self {
            drag: true,
            lift: true,
            atmosphere: Atmosphere::default(),
            cd0: 0.3008,
            cd_spin: 0.0292,
            cl0: 0.583,
            cl1: 2.333,
            cl2: 1.120,
            spin_decay_time: 30.0,
            spin_decay_speed: 44.7,
        }
    }
}

impl Aerodynamics {
    /// Checks the fields, naming the bad one relative to this struct.
    pub fn validate(&self) -> Result<()> {
        self.atmosphere.validate().within("atmosphere")?;
        check_range("cd0", self.cd0, 0.0, 2.0)?;
        check_range("cd_spin", self.cd_spin, 0.0, 1.0)?;
        check_range("cl0", self.cl0, 1e-3, 10.0)?;
        check_range("cl1", self.cl1, 0.0, 100.0)?;
        check_range("cl2", self.cl2, 0.0, 10.0)?;
        check_range("spin_decay_time", self.spin_decay_time, 0.01, 1e6)?;
        check_range("spin_decay_speed", self.spin_decay_speed, 0.1, 1e3)
    }
}

/// The ball and the air it flies through.
#[derive(Clone, Copy, Debug)]
pub struct Projectile {
    /// Mass (kg).
    pub mass: f64,
    /// Radius (m).
    pub radius: f64,
    /// The aerodynamics.
    pub air: Aerodynamics,
    /// k = ½ρA/m (1/m).
    k: f64,
}

/// A ball's state in flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightState {
    /// Centre (m).
    pub position: Vector3<f64>,
    /// Velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Spin (rad/s).
    pub spin: Vector3<f64>,
}

impl Projectile {
    /// A ball of `mass` (kg) and `radius` (m) in `air`.
    pub fn new(mass: f64, radius: f64, air: Aerodynamics) -> Self {
        let area = std::f64::consts::PI * radius * radius;
        Self {
            mass,
            radius,
            air,
            k: 0.5 * air.atmosphere.density() * area / mass,
        }
    }

    /// The aerodynamic acceleration (m/s², without gravity) at velocity `v` and spin `w`.
    pub fn air_acceleration(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
        let speed = v.norm();
        if speed == 0.0 {
            return Vector3::zeros();
        }
        let omega = w.norm();
        let mut a = Vector3::zeros();
        if self.air.drag {
            let cd = self.air.cd0 + self.air.cd_spin * omega / (1000.0 * RPM);
            a -= v * (self.k * cd * speed);
        }
        if self.air.lift && omega > 0.0 {
            let s = self.radius * omega / speed;
            let cl = self.air.cl2 * s / (self.air.cl0 + self.air.cl1 * s);
            a += w.cross(v) * (self.k * cl / omega * speed);
        }
        a
    }

    /// The spin's rate of change (rad/s²) at velocity `v` and spin `w`.
    pub fn spin_rate(&self, v: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
        -w * (v.norm() / (self.air.spin_decay_time * self.air.spin_decay_speed))
    }

    fn derivative(&self, s: &FlightState) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        (
            s.velocity,
            Vector3::new(0.0, 0.0, -GRAVITY) + self.air_acceleration(&s.velocity, &s.spin),
            self.spin_rate(&s.velocity, &s.spin),
        )
    }

    /// One classical RK4 step of `dt` seconds.
    pub fn rk4_step(&self, s: &FlightState, dt: f64) -> FlightState {
        let add =
            |s: &FlightState, d: &(Vector3<f64>, Vector3<f64>, Vector3<f64>), h: f64| FlightState {
                position: s.position + d.0 * h,
                velocity: s.velocity + d.1 * h,
                spin: s.spin + d.2 * h,
            };
        let k1 = self.derivative(s);
        let k2 = self.derivative(&add(s, &k1, dt / 2.0));
        let k3 = self.derivative(&add(s, &k2, dt / 2.0));
        let k4 = self.derivative(&add(s, &k3, dt));
        let mix = |a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>| {
            (a + b * 2.0 + c * 2.0 + d) * (dt / 6.0)
        };
        FlightState {
            position: s.position + mix(k1.0, k2.0, k3.0, k4.0),
            velocity: s.velocity + mix(k1.1, k2.1, k3.1, k4.1),
            spin: s.spin + mix(k1.2, k2.2, k3.2, k4.2),
        }
    }
}

/// Where and when a free flight ended.
#[derive(Clone, Debug)]
pub struct Landing {
    /// Ball centre when its lowest point touches z = 0 (m); `z` equals the radius.
    pub point: Vector3<f64>,
    /// Velocity at landing (m/s).
    pub velocity: Vector3<f64>,
    /// Flight time from the start of the integration (s).
    pub time: f64,
    /// Highest centre height reached (m).
    pub apex: f64,
    /// The ball along the way, one sample every `sample_every` steps, ending at the landing.
    pub path: Vec<FlightSample>,
}

impl Landing {
    /// The landing of a flight that starts on (or below) the ground: where it starts.
    fn at_the_start(s: &FlightState) -> Self {
        Self {
            point: s.position,
            velocity: s.velocity,
            time: 0.0,
            apex: s.position.z,
            path: vec![FlightSample::of(0.0, s)],
        }
    }
}

/// One sample of a flight.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlightSample {
    /// Time (s): since the start of the integration in a [`Landing`], of the swing in a trace.
    pub time: f64,
    /// Ball centre (m).
    pub position: Vector3<f64>,
    /// Spin (rad/s, world axes).
    pub spin: Vector3<f64>,
}

impl FlightSample {
    fn of(time: f64, s: &FlightState) -> Self {
        Self {
            time,
            position: s.position,
            spin: s.spin,
        }
    }
}

/// The adaptive integration's error tolerance per step (m of ball position; velocity and spin
/// errors count by what they move the ball in 0.1 s).
pub const FLIGHT_TOLERANCE: f64 = 1e-7;
/// The adaptive integration's longest step (s).
const FLIGHT_MAX_STEP: f64 = 0.1;
/// The adaptive integration's first step (s).
const FLIGHT_FIRST_STEP: f64 = 0.005;

/// One Dormand–Prince 5(4) step of `h` seconds: the fifth-order state and the error estimate
/// (the difference to the embedded fourth-order one), scaled to metres of ball position.
fn dormand_prince(ball: &Projectile, s: &FlightState, h: f64) -> (FlightState, f64) {
    type D = (Vector3<f64>, Vector3<f64>, Vector3<f64>);
    let at = |coeffs: &[(f64, &D)]| {
        let mut out = *s;
        for (c, d) in coeffs {
            out.position += d.0 * (c * h);
            out.velocity += d.1 * (c * h);
            out.spin += d.2 * (c * h);
        }
        out
    };
    let k1 = ball.derivative(s);
    let k2 = ball.derivative(&at(&[(1.0 / 5.0, &k1)]));
    let k3 = ball.derivative(&at(&[(3.0 / 40.0, &k1), (9.0 / 40.0, &k2)]));
    let k4 = ball.derivative(&at(&[
        (44.0 / 45.0, &k1),
        (-56.0 / 15.0, &k2),
        (32.0 / 9.0, &k3),
    ]));
    let k5 = ball.derivative(&at(&[
        (19372.0 / 6561.0, &k1),
        (-25360.0 / 2187.0, &k2),
        (64448.0 / 6561.0, &k3),
        (-212.0 / 729.0, &k4),
    ]));
    let k6 = ball.derivative(&at(&[
        (9017.0 / 3168.0, &k1),
        (-355.0 / 33.0, &k2),
        (46732.0 / 5247.0, &k3),
        (49.0 / 176.0, &k4),
        (-5103.0 / 18656.0, &k5),
    ]));
    let next = at(&[
        (35.0 / 384.0, &k1),
        (500.0 / 1113.0, &k3),
        (125.0 / 192.0, &k4),
        (-2187.0 / 6784.0, &k5),
        (11.0 / 84.0, &k6),
    ]);
    let k7 = ball.derivative(&next);
    // Fifth minus fourth order weights.
    let e = [
        (71.0 / 57600.0, &k1),
        (-71.0 / 16695.0, &k3),
        (71.0 / 1920.0, &k4),
        (-17253.0 / 339200.0, &k5),
        (22.0 / 525.0, &k6),
        (-1.0 / 40.0, &k7),
    ];
    let (mut dp, mut dv, mut dw) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for (c, d) in e {
        dp += d.0 * (c * h);
        dv += d.1 * (c * h);
        dw += d.2 * (c * h);
    }
    let error = dp.norm() + 0.1 * dv.norm() + 0.1 * ball.radius * dw.norm();
    (next, error)
}

/// The cubic Hermite basis at `u` ∈ [0, 1]: weights of the start value, start slope·h, end
/// value and end slope·h.
fn hermite_basis(u: f64) -> [f64; 4] {
    let (u2, u3) = (u * u, u * u * u);
    [
        2.0 * u3 - 3.0 * u2 + 1.0,
        u3 - 2.0 * u2 + u,
        -2.0 * u3 + 3.0 * u2,
        u3 - u2,
    ]
}

/// The ball's height (m) and vertical speed (m/s) `tau` seconds into a step of `h` seconds from
/// `a` to `b`, by the cubic Hermite interpolant of its height.
fn hermite_height(a: &FlightState, b: &FlightState, h: f64, tau: f64) -> (f64, f64) {
    let (z0, z1, v0, v1) = (a.position.z, b.position.z, a.velocity.z, b.velocity.z);
    let u = tau / h;
    let [h00, h10, h01, h11] = hermite_basis(u);
    let z = h00 * z0 + h10 * h * v0 + h01 * z1 + h11 * h * v1;
    let dz = ((6.0 * u * u - 6.0 * u) * z0
        + (3.0 * u * u - 4.0 * u + 1.0) * h * v0
        + (-6.0 * u * u + 6.0 * u) * z1
        + (3.0 * u * u - 2.0 * u) * h * v1)
        / h;
    (z, dz)
}

/// The state `tau` seconds into a step of `h` seconds from `a` to `b`: position by the cubic
/// Hermite interpolant, velocity and spin linearly (for the recorded path).
fn hermite_state(a: &FlightState, b: &FlightState, h: f64, tau: f64) -> FlightState {
    let u = tau / h;
    let [h00, h10, h01, h11] = hermite_basis(u);
    FlightState {
        position: a.position * h00
            + a.velocity * (h10 * h)
            + b.position * h01
            + b.velocity * (h11 * h),
        velocity: a.velocity + (b.velocity - a.velocity) * u,
        spin: a.spin + (b.spin - a.spin) * u,
    }
}

/// Integrates a free flight from `start` with error-controlled Dormand–Prince 5(4) steps
/// ([`FLIGHT_TOLERANCE`] per step, at most 0.1 s) until the ball touches the ground, or for at
/// most `max_time` seconds (then the last state is returned as the landing). The touchdown is
/// found within the last step by Newton's method on exact integrations from its start, the apex
/// by the Hermite interpolant where the vertical speed changes sign; [`Landing::path`] holds a
/// sample every `sample_interval` seconds (interpolated), the start and the landing.
pub fn fly_adaptive(
    ball: &Projectile,
    start: FlightState,
    max_time: f64,
    sample_interval: f64,
) -> Landing {
    let mut s = start;
    let mut path = vec![FlightSample::of(0.0, &s)];
    let mut apex = s.position.z;
    if s.position.z <= ball.radius {
        return Landing::at_the_start(&s);
    }
    let (mut t, mut h) = (0.0, FLIGHT_FIRST_STEP);
    let mut next_sample = sample_interval;
    while t < max_time {
        h = h.min(max_time - t).max(1e-9);
        let (next, error) = dormand_prince(ball, &s, h);
        let ratio = error / FLIGHT_TOLERANCE;
        let grow = if ratio > 0.0 {
            (0.9 * ratio.powf(-0.2)).clamp(0.2, 5.0)
        } else {
            5.0
        };
        if ratio > 1.0 && h > 1e-6 {
            h *= grow;
            continue;
        }
        if s.velocity.z > 0.0 && next.velocity.z <= 0.0 {
            // The apex: where the interpolated vertical speed is zero.
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if hermite_height(&s, &next, h, mid).1 > 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            apex = apex.max(hermite_height(&s, &next, h, lo).0);
        }
        apex = apex.max(next.position.z);
        if next.position.z <= ball.radius {
            // Touchdown within the step: Newton on the height of exact integrations from the
            // step's start, from the interpolant's guess.
            let mut tau = h * (s.position.z - ball.radius) / (s.position.z - next.position.z);
            for _ in 0..4 {
                let landing = dormand_prince(ball, &s, tau).0;
                let dz = landing.velocity.z.min(-1e-9);
                let step = (landing.position.z - ball.radius) / dz;
                tau = (tau - step).clamp(0.0, h);
                if step.abs() < 1e-12 {
                    break;
                }
            }
            let landing = dormand_prince(ball, &s, tau).0;
            while next_sample < t + tau {
                path.push(FlightSample::of(
                    next_sample,
                    &hermite_state(&s, &next, h, next_sample - t),
                ));
                next_sample += sample_interval;
            }
            path.push(FlightSample::of(t + tau, &landing));
            return Landing {
                point: Vector3::new(landing.position.x, landing.position.y, ball.radius),
                velocity: landing.velocity,
                time: t + tau,
                apex,
                path,
            };
        }
        while next_sample < t + h {
            path.push(FlightSample::of(
                next_sample,
                &hermite_state(&s, &next, h, next_sample - t),
            ));
            next_sample += sample_interval;
        }
        s = next;
        t += h;
        h = (h * grow).min(FLIGHT_MAX_STEP);
    }
    path.push(FlightSample::of(t, &s));
    Landing {
        point: s.position,
        velocity: s.velocity,
        time: t,
        apex,
        path,
    }
}

/// Integrates a free flight from `start` with RK4 steps of `dt` seconds until the ball touches
/// the ground, or for at most `max_time` seconds (then the last state is returned as the
/// landing). Every `sample_every`-th state goes into [`Landing::path`].
pub fn fly_to_ground(
    ball: &Projectile,
    start: FlightState,
    dt: f64,
    max_time: f64,
    sample_every: usize,
) -> Landing {
    let sample_every = sample_every.max(1);
    let mut s = start;
    let mut path = vec![FlightSample::of(0.0, &s)];
    let mut apex = s.position.z;
    let mut t = 0.0;
    let mut step = 0usize;
    if s.position.z <= ball.radius {
        return Landing::at_the_start(&s);
    }
    while t < max_time {
        let next = ball.rk4_step(&s, dt);
        step += 1;
        apex = apex.max(next.position.z);
        if next.position.z <= ball.radius {
            // Linear interpolation of the crossing within the step (error ~ a·dt²/8).
            let f = (s.position.z - ball.radius) / (s.position.z - next.position.z);
            let point = s.position + (next.position - s.position) * f;
            let velocity = s.velocity + (next.velocity - s.velocity) * f;
            path.push(FlightSample {
                time: t + f * dt,
                position: point,
                spin: s.spin + (next.spin - s.spin) * f,
            });
            return Landing {
                point: Vector3::new(point.x, point.y, ball.radius),
                velocity,
                time: t + f * dt,
                apex,
                path,
            };
        }
        s = next;
        t += dt;
        if step.is_multiple_of(sample_every) {
            path.push(FlightSample::of(t, &s));
        }
    }
    path.push(FlightSample::of(t, &s));
    Landing {
        point: s.position,
        velocity: s.velocity,
        time: t,
        apex,
        path,
    }
}

/// A launch as tracking systems report it: speed, vertical and horizontal angle, backspin and
/// sidespin.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Launch {
    /// Speed (m/s).
    pub speed_mps: f64,
    /// Elevation above the horizontal (deg).
    pub launch_angle_deg: f64,
    /// Horizontal angle from the field direction (+X), positive to the left (+Y) (deg).
    pub spray_angle_deg: f64,
    /// Spin about the horizontal axis across the flight that lifts the ball (rpm).
    pub backspin_rpm: f64,
    /// Spin about the axis perpendicular to the flight and the backspin axis; positive curves
    /// the ball to the left (+Y) (rpm).
    pub sidespin_rpm: f64,
}

/// The backspin and sidespin axes of a ball moving along unit `dir`: (b, s) with the Magnus
/// force of +b spin pointing up and that of +s spin pointing left (+Y) for level flight along +X.
pub fn spin_axes(dir: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let across = dir.cross(&Vector3::z());
    let b = if across.norm() > 1e-12 {
        across.normalize()
    } else {
        -Vector3::y()
    };
    (b, b.cross(dir))
}

impl Launch {
    /// The unit direction of the launch.
    pub fn direction(&self) -> Vector3<f64> {
        let (t, p) = (
            self.launch_angle_deg.to_radians(),
            self.spray_angle_deg.to_radians(),
        );
        Vector3::new(t.cos() * p.cos(), t.cos() * p.sin(), t.sin())
    }

    /// The flight state of this launch from `position`.
    pub fn state(&self, position: Vector3<f64>) -> FlightState {
        let dir = self.direction();
        let (b, s) = spin_axes(&dir);
        FlightState {
            position,
            velocity: dir * self.speed_mps,
            spin: (b * self.backspin_rpm + s * self.sidespin_rpm) * RPM,
        }
    }

    /// The launch of a ball leaving with `velocity` and `spin` (rad/s); gyrospin (along the
    /// velocity) has no aerodynamic effect and is left out.
    pub fn of(velocity: &Vector3<f64>, spin: &Vector3<f64>) -> Self {
        let speed = velocity.norm();
        let dir = if speed > 0.0 {
            velocity / speed
        } else {
            Vector3::x()
        };
        let (b, s) = spin_axes(&dir);
        Self {
            speed_mps: speed,
            launch_angle_deg: velocity.z.atan2(velocity.x.hypot(velocity.y)).to_degrees(),
            spray_angle_deg: velocity.y.atan2(velocity.x).to_degrees(),
            backspin_rpm: spin.dot(&b) / RPM,
            sidespin_rpm: spin.dot(&s) / RPM,
        }
    }
}

/// The field: where home plate (the tee) is and which way the ball should go.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    /// The tee's ground position (m).
    pub home: Vector2<f64>,
    /// Unit horizontal vector from home plate to centre field.
    pub direction: Vector2<f64>,
    /// Half-angle of fair territory about `direction` (rad); 45° in baseball.
    pub fair_half_angle: f64,
}

impl Field {
    /// A field with home at `home` facing `direction` (normalised; +X when zero).
    pub fn new(home: Vector2<f64>, direction: Vector2<f64>) -> Self {
        let direction = if direction.norm() > 0.0 {
            direction.normalize()
        } else {
            Vector2::x()
        };
        Self {
            home,
            direction,
            fair_half_angle: std::f64::consts::FRAC_PI_4,
        }
    }

    /// Flight distance (m) of a ball that lands at `point`: its displacement from home projected
    /// on the field direction, floored at 0.
    pub fn distance(&self, point: &Vector2<f64>) -> f64 {
        (point - self.home).dot(&self.direction).max(0.0)
    }

    /// Angle (deg) of `point` from the field direction, positive to the left (counter-clockwise).
    pub fn spray_angle_deg(&self, point: &Vector2<f64>) -> f64 {
        let d = point - self.home;
        let along = d.dot(&self.direction);
        let left = self.direction.x * d.y - self.direction.y * d.x;
        left.atan2(along).to_degrees()
    }

    /// Whether a ball landing at `point` is fair.
    pub fn is_fair(&self, point: &Vector2<f64>) -> bool {
        (point - self.home).norm() > 0.0
            && self.spray_angle_deg(point).abs().to_radians() <= self.fair_half_angle
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vacuum() -> Aerodynamics {
        Aerodynamics {
            drag: false,
            lift: false,
            ..Aerodynamics::default()
        }
    }

    /// A ball launched at 30 m/s, 30° from 1 m in vacuum, and its closed-form landing x (m), time
    /// (s) and apex (m).
    fn vacuum_launch() -> (Projectile, FlightState, (f64, f64, f64)) {
        let ball = Projectile::new(0.145, 0.0366, vacuum());
        let (h, v, angle) = (1.0, 30.0, 30f64.to_radians());
        let start = FlightState {
            position: Vector3::new(0.0, 0.0, h + ball.radius),
            velocity: Vector3::new(v * angle.cos(), 0.0, v * angle.sin()),
            spin: Vector3::new(0.0, -200.0, 0.0),
        };
        let (vx, vz) = (v * angle.cos(), v * angle.sin());
        let t = (vz + (vz * vz + 2.0 * GRAVITY * h).sqrt()) / GRAVITY;
        let apex = h + ball.radius + vz * vz / (2.0 * GRAVITY);
        (ball, start, (vx * t, t, apex))
    }

    /// The adaptive integration against the closed form in vacuum, and against fixed-step RK4 at
    /// 0.1 ms with drag and lift over launches from grounders to pop-ups, with spin either way.
    #[test]
    fn adaptive_flight_matches_the_closed_form_and_fine_rk4() {
        let (ball, start, (x, t, apex)) = vacuum_launch();
        let landing = fly_adaptive(&ball, start, 20.0, 0.01);
        assert!((landing.point.x - x).abs() < 1e-6, "{landing:?}");
        assert!((landing.time - t).abs() < 1e-7);
        assert!((landing.apex - apex).abs() < 1e-6);
        let ball = Projectile::new(0.145, 0.0366, Aerodynamics::default());
        for (speed, deg, rpm) in [
            (45.0, 28.0, -2000.0),
            (20.0, 5.0, 1500.0),
            (35.0, 70.0, -3000.0),
        ] {
            let a = f64::to_radians(deg);
            let start = FlightState {
                position: Vector3::new(0.0, 0.0, 0.7 + ball.radius),
                velocity: Vector3::new(speed * a.cos(), 0.0, speed * a.sin()),
                spin: Vector3::new(0.0, rpm * RPM, 300.0 * RPM),
            };
            let fine = fly_to_ground(&ball, start, 1e-4, 30.0, 100);
            let fast = fly_adaptive(&ball, start, 30.0, 0.01);
            assert!(
                (fast.point - fine.point).norm() < 1e-4,
                "{fast:?}\n{fine:?}"
            );
            assert!((fast.time - fine.time).abs() < 1e-5);
            assert!((fast.apex - fine.apex).abs() < 1e-4);
            // Samples every 10 ms, in order, ending at the landing.
            let times: Vec<f64> = fast.path.iter().map(|p| p.time).collect();
            assert!(times.windows(2).all(|w| w[1] > w[0]));
            assert!(fast.path.len() as f64 >= fast.time / 0.01);
            assert_eq!(fast.path.last().unwrap().time, fast.time);
        }
    }

    #[test]
    fn vacuum_flight_matches_closed_form() {
        let (ball, start, (x, t, apex)) = vacuum_launch();
        let landing = fly_to_ground(&ball, start, 1e-3, 20.0, 10);
        // RK4 is exact for constant acceleration; only the linear interpolation of the crossing
        // errs: a·dt²/8 = 1.2 µm in height, i.e. ~0.1 µs over the descent at ~16 m/s, ~2 µm in x.
        assert!((landing.point.x - x).abs() < 1e-5);
        assert!((landing.time - t).abs() < 1e-6);
        assert!((landing.apex - apex).abs() < 1e-4);
    }

    #[test]
    fn standard_air_is_the_calculators_default_density() {
        // 70 °F, 29.92 inHg, 50 %, 15 ft: 1.194 kg/m³ (0.0745 lb/ft³ in the calculator).
        let rho = Atmosphere::default().density();
        assert!((rho - 1.194).abs() < 2e-3, "{rho}");
        // Coors Field (1580 m) on a 24 °C evening: about 18 % thinner.
        let coors = Atmosphere {
            temperature_c: 24.0,
            elevation_m: 1580.0,
            ..Atmosphere::default()
        };
        assert!(
            (coors.density() / rho - 0.81).abs() < 0.02,
            "{}",
            coors.density()
        );
    }

    #[test]
    fn backspin_lifts_sidespin_curves_left_and_launch_round_trips() {
        let launch = Launch {
            speed_mps: 40.0,
            launch_angle_deg: 25.0,
            spray_angle_deg: 10.0,
            backspin_rpm: 2000.0,
            sidespin_rpm: -500.0,
        };
        let s = launch.state(Vector3::zeros());
        let again = Launch::of(&s.velocity, &s.spin);
        for (a, b) in [
            (launch.speed_mps, again.speed_mps),
            (launch.launch_angle_deg, again.launch_angle_deg),
            (launch.spray_angle_deg, again.spray_angle_deg),
            (launch.backspin_rpm, again.backspin_rpm),
            (launch.sidespin_rpm, again.sidespin_rpm),
        ] {
            assert!((a - b).abs() < 1e-9, "{a} vs {b}");
        }
        let ball = Projectile::new(0.145, 0.0366, Aerodynamics::default());
        let level = Vector3::new(40.0, 0.0, 0.0);
        let (b, side) = spin_axes(&Vector3::x());
        assert!(ball.air_acceleration(&level, &(b * 200.0)).z > 0.0);
        assert!(ball.air_acceleration(&level, &(side * 200.0)).y > 0.0);
    }

    #[test]
    fn field_scores_projection_and_fairness() {
        let f = Field::new(Vector2::zeros(), Vector2::x());
        assert_eq!(f.distance(&Vector2::new(30.0, 40.0)), 30.0);
        assert!(!f.is_fair(&Vector2::new(30.0, 40.0)));
        assert!(f.is_fair(&Vector2::new(40.0, -30.0)));
        assert_eq!(f.distance(&Vector2::new(-5.0, 1.0)), 0.0);
        assert!((f.spray_angle_deg(&Vector2::new(1.0, 1.0)) - 45.0).abs() < 1e-12);
    }
}
