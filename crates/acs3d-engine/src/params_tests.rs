//! Tests of `params.rs`.

use super::*;

#[test]
fn parameters_out_of_range_are_refused_by_name() {
    let cases: Vec<(ColonyParams, &str)> = vec![
        (
            ColonyParams {
                q0: 1.5,
                ..Default::default()
            },
            "q0",
        ),
        (
            ColonyParams {
                q0: -0.1,
                ..Default::default()
            },
            "q0",
        ),
        (
            ColonyParams {
                rho: 0.0,
                ..Default::default()
            },
            "rho",
        ),
        (
            ColonyParams {
                rho: 1.1,
                ..Default::default()
            },
            "rho",
        ),
        (
            ColonyParams {
                mu: 0.0,
                ..Default::default()
            },
            "mu",
        ),
        (
            ColonyParams {
                ants: 0,
                ..Default::default()
            },
            "ants",
        ),
        (
            ColonyParams {
                iterations: 0,
                ..Default::default()
            },
            "iterations",
        ),
        (
            ColonyParams {
                critical_t: 0,
                ..Default::default()
            },
            "critical_t",
        ),
        (
            ColonyParams {
                beta: -1.0,
                ..Default::default()
            },
            "beta",
        ),
        (
            ColonyParams {
                beta: f64::NAN,
                ..Default::default()
            },
            "beta",
        ),
    ];
    for (params, name) in cases {
        match params.validate() {
            Err(ColonyError::InvalidParameter { name: got, .. }) => assert_eq!(got, name),
            other => panic!("{name}: expected an error, got {other:?}"),
        }
    }
    assert!(
        ColonyParams {
            q0: 1.0,
            rho: 1.0,
            mu: 1.0,
            beta: 0.0,
            ..Default::default()
        }
        .validate()
        .is_ok()
    );
}

#[test]
fn every_default_lies_in_its_range() {
    for p in PARAMS {
        p.check(p.default_value())
            .unwrap_or_else(|e| panic!("{}: {e}", p.name));
    }
}

#[test]
fn set_then_get_returns_the_value() {
    let samples = [
        ("ants", Value::Int(7)),
        ("iterations", Value::Int(11)),
        ("q0", Value::Real(0.25)),
        ("rho", Value::Real(0.3)),
        ("mu", Value::Real(0.4)),
        ("beta", Value::Real(3.5)),
        ("critical_t", Value::Int(42)),
        ("heuristic", Value::Choice("goal")),
        ("tau0", Value::Real(0.125)),
        ("backward_share", Value::Real(0.25)),
        ("dead_ends", Value::Choice("prune")),
        ("alpha", Value::Real(1.5)),
        ("p_best", Value::Real(0.01)),
        ("branching_lambda", Value::Real(0.1)),
        ("branching_limit", Value::Real(1.5)),
        ("restart_wait", Value::Int(100)),
    ];
    assert_eq!(samples.len(), PARAMS.len(), "a sample for every parameter");
    for (name, value) in samples {
        let entry = param(name).expect("registered");
        let mut p = ColonyParams::default();
        assert!(
            !(entry.get)(&p).same(value),
            "{name}: sample equals the default"
        );
        (entry.set)(&mut p, value);
        assert!((entry.get)(&p).same(value), "{name}");
    }
}

#[test]
fn ranges_refuse_their_open_ends_and_accept_closed_ones() {
    let rho = param("rho").expect("rho");
    assert!(rho.check(Value::Real(0.0)).is_err());
    assert!(rho.check(Value::Real(1.0)).is_ok());
    let share = param("backward_share").expect("backward_share");
    assert!(share.check(Value::Real(0.0)).is_ok());
    assert!(share.check(Value::Real(1.0)).is_err());
    let iterations = param("iterations").expect("iterations");
    assert!(iterations.check(Value::Int(10_000_000)).is_ok());
    assert!(iterations.check(Value::Int(1_000_000_000_000)).is_err());
    assert!(
        param("q0")
            .expect("q0")
            .check(Value::Real(f64::NAN))
            .is_err()
    );
}

#[test]
fn parse_reads_what_display_writes() {
    for p in PARAMS {
        let v = p.default_value();
        assert!(
            p.parse(&v.to_string()).expect("parses").same(v),
            "{}",
            p.name
        );
    }
    assert!(param("ants").expect("ants").parse("2.5").is_err());
    assert!(param("heuristic").expect("h").parse("nope").is_err());
}

#[test]
fn constant_reasons_equal_the_derived_ones() {
    for p in PARAMS {
        assert_eq!(p.reason, p.derived_reason(), "{}", p.name);
    }
}

#[test]
fn names_are_unique_and_flag_safe() {
    for (i, p) in PARAMS.iter().enumerate() {
        assert!(PARAMS[..i].iter().all(|q| q.name != p.name), "{}", p.name);
        assert!(
            p.name
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_')
        );
    }
}
