//! Names of derived symbols, in one place: the velocity `q_t` and the
//! acceleration `q_tt` of a coordinate `q`, and the two orders in which the
//! state is listed — the state vector y = (q₁ … qₙ, q₁' … qₙ') of every
//! evaluator, integrator and generated module, and the interleaved
//! (q₁, q₁', q₂, q₂', …) variables of the perturbation hierarchy's monomials.

/// Name of the velocity symbol of `q`: `q_t`.
pub fn velocity(q: &str) -> String {
    format!("{q}_t")
}

/// Name of the acceleration symbol of `q`: `q_tt`.
pub fn acceleration(q: &str) -> String {
    format!("{q}_tt")
}

/// The state vector y: the coordinates, then their velocities.
pub fn state_names(coordinates: &[String]) -> Vec<String> {
    coordinates
        .iter()
        .cloned()
        .chain(coordinates.iter().map(|q| velocity(q)))
        .collect()
}

/// The variables of the hierarchy's monomials: each coordinate followed by
/// its velocity.
pub fn interleaved_state(coordinates: &[String]) -> Vec<String> {
    coordinates
        .iter()
        .flat_map(|q| [q.clone(), velocity(q)])
        .collect()
}
