//! The methods by name, the one list of them, and how each is built for a run of `ants`
//! candidates per iteration: what `mecanum tune --method` and `mecanum compare-tuners
//! --methods` choose from.

use std::fmt;
use std::str::FromStr;

use crate::acor::{AcoR, AcoRSettings};
use crate::error::AcoError;
use crate::graph::{GraphAco, GraphAcoSettings};
use crate::optimizer::Optimizer;
#[cfg(feature = "pso")]
use crate::pso::{ParticleSwarmOptimizer, ParticleSwarmSettings};
use crate::random::{RandomSearch, RandomSearchSettings};

/// A tuning method. The particle swarm is always named here, so that names, files and
/// comparisons do not depend on the build; building it ([`Method::optimizer`]) needs the
/// crate's `pso` feature (argmin), and is refused without it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Method {
    /// The paper's ACO on a grid of two-decimal levels (section 3.2, eqs. 29–33),
    /// [`GraphAco`] (`"graph"`).
    Graph,
    /// ACO_R of Socha & Dorigo (2008), [`AcoR`] (`"acor"`).
    AcoR,
    /// Uniform random search, [`RandomSearch`] (`"random"`).
    Random,
    /// Particle swarm optimization, argmin's SPSO 2011 (`"pso"`; feature `pso`).
    ParticleSwarm,
}

impl Method {
    /// All methods, in the fixed order of every output.
    pub const ALL: [Method; 4] = [
        Method::Graph,
        Method::AcoR,
        Method::Random,
        Method::ParticleSwarm,
    ];

    /// The name on the command line and in files: `graph`, `acor`, `random`, `pso`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Graph => "graph",
            Method::AcoR => "acor",
            Method::Random => "random",
            Method::ParticleSwarm => "pso",
        }
    }

    /// A label for tables and figures.
    pub fn label(self) -> &'static str {
        match self {
            Method::Graph => "graph ACO (paper)",
            Method::AcoR => "ACO_R",
            Method::Random => "random search",
            Method::ParticleSwarm => "PSO (argmin)",
        }
    }

    /// The method named `name` among `allowed` (a caller may offer fewer than
    /// [`Method::ALL`]).
    ///
    /// # Errors
    /// [`AcoError::UnknownMethod`] listing the names of `allowed`.
    pub fn parse_among(name: &str, allowed: &[Method]) -> Result<Method, AcoError> {
        allowed
            .iter()
            .copied()
            .find(|m| m.name() == name)
            .ok_or_else(|| AcoError::UnknownMethod {
                name: name.to_owned(),
                expected: allowed
                    .iter()
                    .map(|m| m.name())
                    .collect::<Vec<_>>()
                    .join(", "),
            })
    }

    /// The fewest evaluations the method needs before it can start with `ants` candidates
    /// per iteration: ACO_R evaluates its archive of k = 50 first, PSO its whole swarm.
    pub fn minimum_budget(self, ants: usize) -> usize {
        match self {
            Method::Graph | Method::Random => 1,
            Method::AcoR => AcoRSettings::published().archive_size,
            Method::ParticleSwarm => ants,
        }
    }

    /// The method with `ants` candidates per iteration (evaluated in parallel) for
    /// `iterations` iterations, every other setting at its documented default:
    /// - `graph`: [`GraphAcoSettings::paper`] (α = β = 1, ρ = 0.5, MAX–MIN limits, 0.01
    ///   levels) with `ants` ants;
    /// - `acor`: [`AcoRSettings::published`] (k = 50, q = 10⁻⁴, ξ = 0.85) with m = `ants`
    ///   ants instead of the published 2, so that an iteration's ants run in parallel like
    ///   the other methods'; its archive comes first (iteration 0);
    /// - `random`: `ants` uniform samples per iteration;
    /// - `pso`: SPSO 2011's coefficients with `ants` particles instead of its 40, for
    ///   `iterations` iterations after the swarm's initialization (iteration 0).
    ///
    /// An evaluation budget ([`crate::Budget`]) may end any of them earlier.
    ///
    /// # Errors
    /// [`AcoError::InvalidSetting`] for counts the method rejects (0, or fewer than 2
    /// particles), [`AcoError::MethodNotBuilt`] for `pso` without the `pso` feature.
    pub fn optimizer(self, ants: usize, iterations: usize) -> Result<Box<dyn Optimizer>, AcoError> {
        Ok(match self {
            Method::Graph => Box::new(GraphAco::new(GraphAcoSettings {
                ants,
                iterations,
                ..GraphAcoSettings::paper()
            })?),
            Method::AcoR => Box::new(AcoR::new(AcoRSettings {
                ants,
                iterations,
                ..AcoRSettings::published()
            })?),
            Method::Random => Box::new(RandomSearch::new(RandomSearchSettings {
                samples_per_iteration: ants,
                iterations,
            })?),
            #[cfg(feature = "pso")]
            Method::ParticleSwarm => {
                Box::new(ParticleSwarmOptimizer::new(ParticleSwarmSettings {
                    particles: ants,
                    iterations,
                    ..ParticleSwarmSettings::spso2011()
                })?)
            }
            #[cfg(not(feature = "pso"))]
            Method::ParticleSwarm => {
                return Err(AcoError::MethodNotBuilt {
                    method: self.name(),
                    feature: "pso",
                });
            }
        })
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = AcoError;

    /// Any of [`Method::ALL`]; [`Method::parse_among`] offers fewer.
    fn from_str(name: &str) -> Result<Self, Self::Err> {
        Method::parse_among(name, &Method::ALL)
    }
}

/// As its name, the form of the command line (`"acor"`), with the `serde` feature.
#[cfg(feature = "serde")]
impl serde::Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}
