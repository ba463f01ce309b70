//! Invalid bounds, settings and budgets are error values naming what is wrong.

use mecanum_aco::test_functions::Sphere;
use mecanum_aco::{
    AcoError, AcoR, AcoRSettings, Bounds, Budget, GraphAco, GraphAcoSettings, Method, Optimizer,
    RandomSearch, RandomSearchSettings,
};

#[test]
fn invalid_bounds_are_rejected() {
    assert_eq!(Bounds::new(vec![], vec![]), Err(AcoError::EmptyBounds));
    assert_eq!(
        Bounds::new(vec![0.0], vec![1.0, 2.0]),
        Err(AcoError::BoundsLengthMismatch { lower: 1, upper: 2 })
    );
    for (lo, hi) in [
        (1.0, 1.0),
        (2.0, 1.0),
        (f64::NAN, 1.0),
        (0.0, f64::INFINITY),
        (-f64::MAX, f64::MAX),
    ] {
        let e = Bounds::new(vec![0.0, lo], vec![1.0, hi]).unwrap_err();
        assert!(
            matches!(e, AcoError::InvalidBound { index: 1, .. }),
            "[{lo}, {hi}]: {e:?}"
        );
    }
    let b = Bounds::uniform(3, 0.0, 30.0).unwrap();
    assert_eq!(b.dimension(), 3);
    assert!(b.contains(&[0.0, 15.0, 30.0]) && !b.contains(&[0.0, 31.0, 1.0]));
}

fn invalid_name(e: AcoError) -> &'static str {
    match e {
        AcoError::InvalidSetting { name, .. } => name,
        other => panic!("expected InvalidSetting, got {other:?}"),
    }
}

#[test]
fn invalid_graph_settings_are_rejected() {
    let p = GraphAcoSettings::paper;
    let cases: Vec<(GraphAcoSettings, &str)> = vec![
        (GraphAcoSettings { ants: 0, ..p() }, "ants"),
        (
            GraphAcoSettings {
                iterations: 0,
                ..p()
            },
            "iterations",
        ),
        (
            GraphAcoSettings {
                resolution: 0.0,
                ..p()
            },
            "resolution",
        ),
        (GraphAcoSettings { alpha: -1.0, ..p() }, "alpha"),
        (
            GraphAcoSettings {
                beta: f64::NAN,
                ..p()
            },
            "beta",
        ),
        (
            GraphAcoSettings {
                evaporation: 0.0,
                ..p()
            },
            "evaporation",
        ),
        (
            GraphAcoSettings {
                evaporation: 1.5,
                ..p()
            },
            "evaporation",
        ),
        (
            GraphAcoSettings {
                deposit: 0.0,
                ..p()
            },
            "deposit",
        ),
        (
            GraphAcoSettings {
                min_trail_ratio: -0.1,
                ..p()
            },
            "min_trail_ratio",
        ),
    ];
    for (settings, name) in cases {
        assert_eq!(invalid_name(GraphAco::new(settings).unwrap_err()), name);
    }
}

#[test]
fn invalid_acor_and_random_settings_are_rejected() {
    let p = AcoRSettings::published;
    let cases: Vec<(AcoRSettings, &str)> = vec![
        (
            AcoRSettings {
                archive_size: 1,
                ..p()
            },
            "archive_size",
        ),
        (AcoRSettings { ants: 0, ..p() }, "ants"),
        (
            AcoRSettings {
                iterations: 0,
                ..p()
            },
            "iterations",
        ),
        (
            AcoRSettings {
                locality: 0.0,
                ..p()
            },
            "locality",
        ),
        (
            AcoRSettings {
                convergence: f64::INFINITY,
                ..p()
            },
            "convergence",
        ),
    ];
    for (settings, name) in cases {
        assert_eq!(invalid_name(AcoR::new(settings).unwrap_err()), name);
    }
    let e = RandomSearch::new(RandomSearchSettings {
        samples_per_iteration: 0,
        iterations: 1,
    });
    assert_eq!(invalid_name(e.unwrap_err()), "samples_per_iteration");
}

#[test]
fn budgets_the_method_cannot_use_are_rejected() {
    let bounds = Bounds::uniform(2, 0.0, 1.0).unwrap();
    let graph = GraphAco::new(GraphAcoSettings::paper()).unwrap();
    let e = graph
        .minimize(&Sphere, &bounds, &Budget::evaluations(0), 0, None)
        .unwrap_err();
    assert_eq!(invalid_name(e), "max_evaluations");
    let acor = AcoR::new(AcoRSettings::published()).unwrap();
    let e = acor
        .minimize(&Sphere, &bounds, &Budget::evaluations(49), 0, None)
        .unwrap_err();
    assert_eq!(
        e,
        AcoError::BudgetTooSmall {
            method: "acor",
            needed: 50,
            max_evaluations: 49
        }
    );
}

#[test]
fn too_fine_a_grid_is_rejected_before_any_evaluation() {
    let bounds = Bounds::uniform(2, 0.0, 1e6).unwrap();
    let graph = GraphAco::new(GraphAcoSettings::paper()).unwrap();
    let e = graph
        .minimize(&Sphere, &bounds, &Budget::unlimited(), 0, None)
        .unwrap_err();
    assert!(
        matches!(e, AcoError::TooManyLevels { index: 0, .. }),
        "{e:?}"
    );
}

#[test]
fn methods_are_named_and_parsed() {
    for m in Method::ALL {
        assert_eq!(m.name().parse::<Method>(), Ok(m));
    }
    assert_eq!(
        "ants".parse::<Method>(),
        Err(AcoError::UnknownMethod {
            name: "ants".to_owned(),
            expected: "graph, acor, random, pso".to_owned(),
        })
    );
    assert_eq!(Method::AcoR.to_string(), "acor");
    // A caller offering fewer methods (`mecanum tune --method`) names only those.
    let own = [Method::Graph, Method::AcoR, Method::Random];
    let refused = Method::parse_among("pso", &own).expect_err("not offered");
    assert_eq!(
        refused.to_string(),
        "unknown optimization method `pso`; expected one of graph, acor, random"
    );
    assert_eq!(Method::parse_among("random", &own), Ok(Method::Random));
}

#[test]
fn each_method_builds_the_optimizer_of_its_name() {
    for m in [Method::Graph, Method::AcoR, Method::Random] {
        let optimizer = m.optimizer(30, 2).expect("valid counts");
        assert_eq!(optimizer.name(), m.name());
    }
    assert!(matches!(
        Method::Graph.optimizer(0, 2),
        Err(AcoError::InvalidSetting { name: "ants", .. })
    ));
    // Without the `pso` feature the swarm is named but refused, with the feature to enable.
    #[cfg(not(feature = "pso"))]
    assert_eq!(
        Method::ParticleSwarm.optimizer(30, 2).err(),
        Some(AcoError::MethodNotBuilt {
            method: "pso",
            feature: "pso"
        })
    );
}
