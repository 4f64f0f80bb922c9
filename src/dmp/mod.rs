//! Discrete Dynamic Movement Primitives in the form of Ijspeert et al. (2013), one transformation
//! system per joint sharing one canonical system.
//!
//! Notation (per joint): position y, scaled velocity z = τ ẏ, start y₀, goal g, duration τ (s),
//! phase x (1 → 0), forcing term f:
//!
//! ```text
//! τ ż = α_z (β_z (g − y) − z) + f(x)          transformation system
//! τ ẏ = z
//! τ ẋ = −α_x x        ⇒  x(t) = exp(−α_x t / τ)  canonical system (solved exactly)
//! f(x) = Σᵢ ψᵢ(x) wᵢ / Σᵢ ψᵢ(x) · x             ψᵢ(x) = exp(−hᵢ (x − cᵢ)²)
//! ```
//!
//! The forcing term is linear in the weights: `f = wᵀ φ(x)` with the features
//! `φᵢ(x) = ψᵢ(x) x / Σⱼ ψⱼ(x)` ([`Basis::features`]); a policy over the weights acts on φ. Unlike
//! Ijspeert et al., f is not multiplied by (g − y₀): several joints of a swing start and end at
//! nearly the same angle, where that factor would silence or inflate their weights. f is in the
//! units of y (rad), as τ² ÿ.

mod basis;
mod demonstration;
mod imitation;
mod primitive;

pub use basis::Basis;
pub use demonstration::Demonstration;
pub use imitation::fit_weights;
pub use primitive::{Dmp, DmpConfig, DmpState};
