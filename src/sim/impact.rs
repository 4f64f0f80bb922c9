//! The bat–ball collision, resolved as one instantaneous impulse between two free rigid bodies.
//!
//! During the ~1 ms a baseball touches a bat, the hands play no part: the bat acts as a free body
//! with its own mass and inertia (Nathan 2000, "Dynamics of the baseball–bat collision", Am. J.
//! Phys. 68:979). The impulse J on the ball at the contact point follows Brach's algebraic impact
//! model (Brach 1989, "Rigid body collisions", J. Appl. Mech. 56:133), as used for ball–bat
//! collisions by Cross & Nathan (2006, Am. J. Phys. 74:896) and Kensrud, Nathan & Smith (2017,
//! Am. J. Phys. 85:503, a swinging bat and a ball at rest, as on a tee): with v the velocity of the
//! ball's contact point relative to the bat's, split into its normal part vₙ and tangential part
//! vₜ, and K the 3 × 3 inverse effective mass of the contact (both bodies' masses and inertias),
//!
//! ```text
//! K J = −(1 + e) vₙ n − (1 + e_T) vₜ          (normal restitution e, tangential restitution e_T)
//! if |Jₜ| > μ Jₙ:  J = Jₙ (n − μ t̂),  Jₙ = −(1 + e) vₙ / nᵀK(n − μ t̂)   (sliding)
//! ```
//!
//! - **Normal COR** e(v, x) = e_ss(v) · g(x). e_ss falls linearly with the normal relative speed
//!   v: 0.546 at 25.9 m/s (85 ft/s, the Major League ball specification's COR on northern white
//!   ash) to 0.50 at 61 m/s (136 mph, the NCAA BBCOR limit, set to match wood bats at their sweet
//!   spot), i.e. 0.0013 per m/s. g(x) is 1 at the sweet spot (0.15 m from the barrel's tip, the
//!   5–7 in of Adair's "The Physics of Baseball") and falls to `cor_floor` (0.55) away from it
//!   with a Gaussian of width 0.10 m: a shape assumption after the vibrational losses computed by
//!   Nathan (2000), not a fit to data.
//! - **Tangential COR** e_T = 0.2: the ball grips the bat and its tangential compliance returns
//!   part of the tangential velocity; Kensrud et al. (2017) measured spins up to 40 % above
//!   rolling (e_T = 0.4 would be 40 %), Cross & Nathan (2006) similar; 0.2 is in that range.
//! - **Friction** μ = 0.5 bounds the tangential impulse for glancing blows.
//! - **Effective mass**: K holds the bat link's URDF mass and inertia about its centre of mass,
//!   and the ball as a uniform sphere (I = 0.4 m r²).

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Result, check_range};
use crate::sim::bat::BatModel;

/// The collision model's constants.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImpactConfig {
    /// Normal COR at the sweet spot at [`Self::cor_reference_speed`]. Default 0.546.
    pub cor_reference: f64,
    /// Normal relative speed of [`Self::cor_reference`] (m/s). Default 25.9.
    pub cor_reference_speed: f64,
    /// Fall of the COR per m/s of normal relative speed. Default 0.0013.
    pub cor_slope: f64,
    /// Distance of the sweet spot from the bat's tip (m). Default 0.15.
    pub sweet_spot_from_tip: f64,
    /// Width of the COR's fall-off along the bat (m). Default 0.10.
    pub cor_width: f64,
    /// COR far from the sweet spot as a fraction of the sweet spot's. Default 0.55.
    pub cor_floor: f64,
    /// Tangential COR e_T. Default 0.2.
    pub tangential_cor: f64,
    /// Ball–bat friction coefficient μ. Default 0.5.
    pub friction: f64,
    /// The ball's moment of inertia as a fraction of m r². Default 0.4 (a uniform sphere).
    pub ball_inertia_factor: f64,
}

impl Default for ImpactConfig {
    fn default() -> Self {
        Self {
            cor_reference: 0.546,
            cor_reference_speed: 25.9,
            cor_slope: 0.0013,
            sweet_spot_from_tip: 0.15,
            cor_width: 0.10,
            cor_floor: 0.55,
            tangential_cor: 0.2,
            friction: 0.5,
            ball_inertia_factor: 0.4,
        }
    }
}

impl ImpactConfig {
    /// Checks the fields, naming the bad one relative to this struct.
    pub fn validate(&self) -> Result<()> {
        check_range("cor_reference", self.cor_reference, 0.0, 1.0)?;
        check_range("cor_reference_speed", self.cor_reference_speed, 0.0, 200.0)?;
        check_range("cor_slope", self.cor_slope, 0.0, 0.1)?;
        check_range("sweet_spot_from_tip", self.sweet_spot_from_tip, 0.0, 2.0)?;
        check_range("cor_width", self.cor_width, 1e-3, 10.0)?;
        check_range("cor_floor", self.cor_floor, 0.0, 1.0)?;
        check_range("tangential_cor", self.tangential_cor, 0.0, 1.0)?;
        check_range("friction", self.friction, 0.0, 5.0)?;
        check_range("ball_inertia_factor", self.ball_inertia_factor, 0.1, 1.0)
    }

    /// The normal COR at normal relative speed `speed` (m/s) and `from_tip` metres from the tip.
    pub fn cor(&self, speed: f64, from_tip: f64) -> f64 {
        let sweet = self.cor_reference - self.cor_slope * (speed - self.cor_reference_speed);
        let d = (from_tip - self.sweet_spot_from_tip) / self.cor_width;
        let place = self.cor_floor + (1.0 - self.cor_floor) * (-d * d).exp();
        (sweet * place).clamp(0.0, 1.0)
    }
}

/// The ball's state (m, m/s, rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BallState {
    /// Centre.
    pub position: Vector3<f64>,
    /// Velocity of the centre.
    pub velocity: Vector3<f64>,
    /// Angular velocity.
    pub spin: Vector3<f64>,
}

/// The bat as a free rigid body at the moment of impact (world frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BatState {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass (kg·m²).
    pub inertia: Matrix3<f64>,
    /// Velocity of the centre of mass (m/s).
    pub velocity: Vector3<f64>,
    /// Angular velocity (rad/s).
    pub angular_velocity: Vector3<f64>,
}

impl BatState {
    /// Velocity of the bat's material point at `p` (m/s).
    pub fn velocity_at(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.velocity + self.angular_velocity.cross(&(p - self.com))
    }
}

/// Where the bat met the ball.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactGeometry {
    /// Contact point (m).
    pub point: Vector3<f64>,
    /// Unit normal from the bat into the ball.
    pub normal: Vector3<f64>,
    /// Distance of the contact point from the bat's tip along its axis (m).
    pub from_tip: f64,
}

/// What the impact did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactResult {
    /// The ball's velocity and spin right after.
    pub ball: BallState,
    /// Impulse on the ball (N·s); the bat receives its opposite at the contact point.
    pub impulse: Vector3<f64>,
    /// The normal COR applied.
    pub cor: f64,
    /// Normal relative speed of approach (m/s).
    pub approach_speed: f64,
    /// Speed of the bat's material point at the contact (m/s).
    pub bat_speed: f64,
    /// Collision efficiency q = (v_out − v_bat)/(v_bat − v_in), along the normal.
    pub collision_efficiency: f64,
    /// The bat's effective mass along the normal at the contact (kg).
    pub bat_effective_mass: f64,
    /// Whether the ball slid on the bat (the friction bound was reached).
    pub sliding: bool,
}

fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Resolves the impact of `ball` (mass `ball_mass` kg, radius `ball_radius` m) with `bat` at
/// `contact`; `None` when the two are not approaching there.
pub fn resolve(
    config: &ImpactConfig,
    ball_mass: f64,
    ball_radius: f64,
    ball: &BallState,
    bat: &BatState,
    contact: &ContactGeometry,
) -> Option<ImpactResult> {
    let n = contact.normal;
    let r_ball = -n * ball_radius;
    let r_bat = contact.point - bat.com;
    let v_bat_point = bat.velocity_at(&contact.point);
    let v_rel = ball.velocity + ball.spin.cross(&r_ball) - v_bat_point;
    let vn = v_rel.dot(&n);
    if vn >= 0.0 {
        return None;
    }
    let vt = v_rel - n * vn;
    let ball_inertia = config.ball_inertia_factor * ball_mass * ball_radius * ball_radius;
    let inv_bat_inertia = bat.inertia.try_inverse()?;
    let (sb, sp) = (skew(&r_ball), skew(&r_bat));
    let k_bat = Matrix3::identity() / bat.mass - sp * inv_bat_inertia * sp;
    let k = Matrix3::identity() / ball_mass - sb * sb / ball_inertia + k_bat;
    let cor = config.cor(-vn, contact.from_tip);
    let target = -n * ((1.0 + cor) * vn) - vt * (1.0 + config.tangential_cor);
    let mut impulse = k.try_inverse()? * target;
    let jn = impulse.dot(&n);
    let jt = impulse - n * jn;
    let mu = config.friction;
    let mut sliding = false;
    if jt.norm() > mu * jn && vt.norm() > 1e-12 {
        let t = vt / vt.norm();
        let dir = n - t * mu;
        let jn = -(1.0 + cor) * vn / n.dot(&(k * dir));
        impulse = dir * jn;
        sliding = true;
    }
    let velocity = ball.velocity + impulse / ball_mass;
    let spin = ball.spin + r_ball.cross(&impulse) / ball_inertia;
    let v_bat_n = v_bat_point.dot(&n);
    let v_in_n = ball.velocity.dot(&n);
    Some(ImpactResult {
        ball: BallState {
            position: ball.position,
            velocity,
            spin,
        },
        impulse,
        cor,
        approach_speed: -vn,
        bat_speed: v_bat_point.norm(),
        collision_efficiency: (velocity.dot(&n) - v_bat_n) / (v_bat_n - v_in_n),
        bat_effective_mass: 1.0 / n.dot(&(k_bat * n)),
        sliding,
    })
}

/// A square blow on a ball at rest (a tee): the material point of `bat` (in its own frame)
/// `from_tip` m from the tip moves at `bat_speed` m/s across the bat's axis and meets the ball
/// head-on there. The bat is a free body for the millisecond of contact (Nathan 2000), so the
/// result depends on that point's velocity and the bat's mass and inertia, not on how the hands
/// turn it; `None` for a bat at rest.
pub fn square_blow_on_a_tee(
    config: &ImpactConfig,
    ball_mass: f64,
    ball_radius: f64,
    bat: &BatModel,
    bat_speed: f64,
    from_tip: f64,
) -> Option<ImpactResult> {
    let axis = bat.axis();
    let across = if axis.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let normal = (across - axis * axis.dot(&across)).normalize();
    let point = bat.point_from_tip(from_tip);
    let state = BatState {
        mass: bat.mass,
        com: bat.com,
        inertia: bat.inertia,
        velocity: normal * bat_speed,
        angular_velocity: Vector3::zeros(),
    };
    let ball = BallState {
        position: point + normal * ball_radius,
        velocity: Vector3::zeros(),
        spin: Vector3::zeros(),
    };
    let contact = ContactGeometry {
        point,
        normal,
        from_tip,
    };
    resolve(config, ball_mass, ball_radius, &ball, &state, &contact)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A bat of a point mass M moving at V along x hitting a ball at rest head-on: the textbook
    /// one-dimensional result v = (1 + e) M V / (M + m), no spin.
    #[test]
    fn head_on_impact_matches_the_one_dimensional_collision() {
        let config = ImpactConfig {
            cor_slope: 0.0,
            cor_floor: 1.0,
            ..ImpactConfig::default()
        };
        let (m, r, big_m, speed) = (0.145, 0.0366, 0.9, 20.0);
        let bat = BatState {
            mass: big_m,
            com: Vector3::new(-0.05, 0.0, 0.0),
            // A tiny inertia about an axis through the contact point's line: pure translation.
            inertia: Matrix3::identity() * 1e6,
            velocity: Vector3::new(speed, 0.0, 0.0),
            angular_velocity: Vector3::zeros(),
        };
        let ball = BallState {
            position: Vector3::new(r, 0.0, 0.0),
            velocity: Vector3::zeros(),
            spin: Vector3::zeros(),
        };
        let contact = ContactGeometry {
            point: Vector3::zeros(),
            normal: Vector3::x(),
            from_tip: config.sweet_spot_from_tip,
        };
        let out = resolve(&config, m, r, &ball, &bat, &contact).unwrap();
        let e = config.cor_reference;
        let expected = (1.0 + e) * big_m * speed / (big_m + m);
        assert!((out.ball.velocity.x - expected).abs() < 1e-6, "{out:?}");
        assert!(out.ball.spin.norm() < 1e-9);
        // q = (e − r)/(1 + r), r = m / M_eff.
        let ratio = m / big_m;
        assert!((out.collision_efficiency - (e - ratio) / (1.0 + ratio)).abs() < 1e-6);
    }

    /// An undercut: the bat's motion along x, the normal tilted up by 30°. The ball leaves above
    /// the horizontal with backspin (spin about −y for motion along +x), and the grip gives more
    /// spin than sliding would.
    #[test]
    fn an_undercut_gives_loft_and_backspin() {
        let config = ImpactConfig::default();
        let (m, r) = (0.145, 0.0366);
        let a = 30f64.to_radians();
        let n = Vector3::new(a.cos(), 0.0, a.sin());
        let bat = BatState {
            mass: 0.9,
            com: Vector3::new(0.0, -0.15, 0.0),
            inertia: Matrix3::from_diagonal(&Vector3::new(0.036, 0.0004, 0.036)),
            velocity: Vector3::new(25.0, 0.0, 0.0),
            angular_velocity: Vector3::zeros(),
        };
        let ball = BallState {
            position: n * r,
            velocity: Vector3::zeros(),
            spin: Vector3::zeros(),
        };
        let contact = ContactGeometry {
            point: Vector3::zeros(),
            normal: n,
            from_tip: 0.15,
        };
        let out = resolve(&config, m, r, &ball, &bat, &contact).unwrap();
        let v = out.ball.velocity;
        let launch = v.z.atan2(v.x).to_degrees();
        assert!(launch > 5.0 && launch < 30.0, "launch {launch}°");
        assert!(
            out.ball.spin.y < -50.0,
            "backspin {:?} rad/s",
            out.ball.spin
        );
        let no_grip = ImpactConfig {
            tangential_cor: 0.0,
            friction: 0.0,
            ..config
        };
        let slide = resolve(&no_grip, m, r, &ball, &bat, &contact).unwrap();
        assert!(slide.ball.spin.norm() < 1e-9 && out.ball.spin.norm() > 100.0);
    }

    /// A square blow with a wood bat at the sweet spot: the ball leaves along the blow at
    /// (1 + q) times the bat's speed, q the collision efficiency, which is about 0.2 at the sweet
    /// spot of a wood bat (Nathan 2003, "Characterizing the performance of baseball bats", Am. J.
    /// Phys. 71:134; hence the field rule exit ≈ 1.2 × bat speed on a tee); no spin.
    #[test]
    fn a_square_blow_on_a_tee_leaves_at_one_plus_q_times_the_bat() {
        let config = ImpactConfig::default();
        let spec = crate::sim::bat::BatPreset::Standard.spec();
        let bat = BatModel::of(&spec.link("bat")).unwrap();
        let out = square_blow_on_a_tee(&config, 0.145, 0.0366, &bat, 31.0, 0.15).unwrap();
        let q = out.collision_efficiency;
        assert!((0.15..0.3).contains(&q), "q {q}");
        let exit = out.ball.velocity.norm();
        assert!((exit - (1.0 + q) * 31.0).abs() < 1e-9, "exit {exit}");
        assert!(out.ball.spin.norm() < 1e-9);
        assert!(square_blow_on_a_tee(&config, 0.145, 0.0366, &bat, 0.0, 0.15).is_none());
    }

    #[test]
    fn the_cor_peaks_at_the_sweet_spot_and_falls_with_speed() {
        let c = ImpactConfig::default();
        assert!((c.cor(25.9, 0.15) - 0.546).abs() < 1e-12);
        assert!((c.cor(60.9, 0.15) - 0.5005).abs() < 1e-3);
        assert!(c.cor(25.9, 0.0) < 0.75 * c.cor(25.9, 0.15));
        assert!(c.cor(25.9, 0.5) < 0.6 * c.cor(25.9, 0.15));
    }
}
