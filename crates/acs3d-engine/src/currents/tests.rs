//! Tests of the current field (interpolation, missing values, axes) and of the time cost
//! (eqs. C1, C2): closed forms for uniform currents, impassable pieces, and laws as properties.

use proptest::prelude::*;

use super::*;

const TOL: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOL * b.abs().max(1.0)
}

/// A field that gives one current west of `split_east` and another east of it.
struct Split {
    split_east: f64,
    west: [f64; 2],
    east: [f64; 2],
}

impl Currents for Split {
    fn current(&self, p: [f64; 3]) -> Option<[f64; 2]> {
        Some(if p[0] < self.split_east {
            self.west
        } else {
            self.east
        })
    }
}

/// A field with no data east of `edge`.
struct Coast {
    edge: f64,
}

impl Currents for Coast {
    fn current(&self, p: [f64; 3]) -> Option<[f64; 2]> {
        (p[0] < self.edge).then_some([0.0, 0.0])
    }
}

fn cost(speed: f64, samples: usize) -> TimeCost {
    TimeCost::new(speed, samples).expect("valid time cost")
}

#[test]
fn eq_c2_zero_current_costs_length_over_speed() {
    let (a, b) = ([10.0, -20.0, -5.0], [310.0, 380.0, -125.0]);
    let length = (300.0f64 * 300.0 + 400.0 * 400.0 + 120.0 * 120.0).sqrt();
    let t = cost(1.5, 4)
        .segment_time(&UniformCurrent([0.0, 0.0]), a, b)
        .expect("passable");
    assert!(close(t, length / 1.5), "{t} vs {}", length / 1.5);
}

#[test]
fn eq_c1_c2_uniform_current_along_the_route_gives_distance_over_v_plus_c() {
    let (a, b) = ([0.0, 0.0, -10.0], [1000.0, 0.0, -10.0]);
    let time = cost(2.0, 4);
    let with = time.segment_time(&UniformCurrent([0.5, 0.0]), a, b);
    assert!(close(with.expect("passable"), 1000.0 / 2.5));
    // Against the same current the vehicle makes V − c over the ground.
    let against = time.segment_time(&UniformCurrent([0.5, 0.0]), b, a);
    assert!(close(against.expect("passable"), 1000.0 / 1.5));
}

#[test]
fn eq_c1_uniform_cross_current_gives_the_speed_left_over_sqrt_v2_minus_c2() {
    // Heading into a 0.6 m/s cross-current, 0.8 of a 1 m/s vehicle's speed remains along track.
    let (a, b) = ([0.0, 0.0, -10.0], [800.0, 0.0, -10.0]);
    let t = cost(1.0, 4).segment_time(&UniformCurrent([0.0, 0.6]), a, b);
    assert!(close(t.expect("passable"), 800.0 / 0.8));
    assert!(close(
        ground_speed([0.0, 0.6], [1.0, 0.0, 0.0], 1.0).expect("passable"),
        0.8
    ));
}

#[test]
fn eq_c1_a_vertical_segment_feels_the_current_only_as_drift_to_be_held() {
    // ê = (0, 0, −1): c·ê = 0, so s = √(V² − |c|²).
    let s = ground_speed([0.3, 0.4], [0.0, 0.0, -1.0], 1.3).expect("passable");
    assert!(close(s, (1.69f64 - 0.25).sqrt()));
}

#[test]
fn eq_c1_refuses_a_cross_current_stronger_than_the_vehicle() {
    // V² − |c|² + (c·ê)² = 1 − 1.21 + 0 < 0: no heading holds the line.
    assert_eq!(
        ground_speed([0.0, 1.1], [1.0, 0.0, 0.0], 1.0),
        Err(Impassable::TooStrong { piece: 0 })
    );
}

#[test]
fn eq_c1_refuses_a_head_current_at_or_above_the_vehicle_speed() {
    // Head-on at 2 m/s: the root exists (s = −2 + 1 = −1) but the vehicle goes backwards.
    assert_eq!(
        ground_speed([-2.0, 0.0], [1.0, 0.0, 0.0], 1.0),
        Err(Impassable::NoHeadway { piece: 0 })
    );
    // Exactly V head-on: s = 0, the vehicle stands still; refused.
    assert_eq!(
        ground_speed([-1.0, 0.0], [1.0, 0.0, 0.0], 1.0),
        Err(Impassable::NoHeadway { piece: 0 })
    );
    // A cross-current of exactly V with no along-track part leaves discriminant 0 and s = 0.
    assert_eq!(
        ground_speed([0.0, 1.0], [1.0, 0.0, 0.0], 1.0),
        Err(Impassable::NoHeadway { piece: 0 })
    );
}

#[test]
fn eq_c2_names_the_impassable_piece() {
    let (a, b) = ([0.0, 0.0, -1.0], [1000.0, 0.0, -1.0]);
    // The third of four pieces (midpoint x = 625) is the first east of the split.
    let strong = Split {
        split_east: 600.0,
        west: [0.0, 0.0],
        east: [0.0, 3.0],
    };
    assert_eq!(
        cost(1.0, 4).segment_time(&strong, a, b),
        Err(Impassable::TooStrong { piece: 2 })
    );
    let head = Split {
        split_east: 600.0,
        west: [0.0, 0.0],
        east: [-3.0, 0.0],
    };
    assert_eq!(
        cost(1.0, 4).segment_time(&head, a, b),
        Err(Impassable::NoHeadway { piece: 2 })
    );
    // Piece midpoints at 125, 375, 625, 875: land from x = 800 on stops the last piece only.
    assert_eq!(
        cost(1.0, 4).segment_time(&Coast { edge: 800.0 }, a, b),
        Err(Impassable::NoCurrentData { piece: 3 })
    );
    assert!(
        cost(1.0, 4)
            .segment_time(&Coast { edge: 900.0 }, a, b)
            .is_ok()
    );
}

#[test]
fn eq_c2_samples_the_current_at_piece_midpoints() {
    // Still water on the first half, a 1 m/s following current on the second: two pieces of
    // 250 m at 1 m/s and two at 2 m/s.
    let field = Split {
        split_east: 500.0,
        west: [0.0, 0.0],
        east: [1.0, 0.0],
    };
    let t = cost(1.0, 4).segment_time(&field, [0.0, 0.0, -1.0], [1000.0, 0.0, -1.0]);
    assert!(close(t.expect("passable"), 2.0 * 250.0 + 2.0 * 125.0));
    // One piece samples x = 500 only, already in the following current.
    let t = cost(1.0, 1).segment_time(&field, [0.0, 0.0, -1.0], [1000.0, 0.0, -1.0]);
    assert!(close(t.expect("passable"), 500.0));
}

#[test]
fn a_zero_length_segment_costs_nothing() {
    let p = [5.0, 5.0, -5.0];
    assert_eq!(
        cost(1.0, 4).segment_time(&Coast { edge: 0.0 }, p, p),
        Ok(0.0)
    );
}

#[test]
fn time_cost_refuses_bad_speed_and_samples() {
    for speed in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err = TimeCost::new(speed, 4).expect_err("bad speed");
        assert!(err.to_string().contains("speed_mps"), "{err}");
    }
    let err = TimeCost::new(1.0, 0).expect_err("no samples");
    assert!(err.to_string().contains("current_samples = 0"), "{err}");
    for speed in [1e20, 1e4, 1e-4, 1e-20] {
        let err = TimeCost::new(speed, 4).expect_err("speed beyond the model");
        assert!(err.to_string().contains("0.001 … 1000 m/s"), "{err}");
    }
    let err = TimeCost::new(1.0, 1_000_000_000).expect_err("too many samples");
    assert!(err.to_string().contains("at most 1000"), "{err}");
    assert!(TimeCost::new(1e3, MAX_CURRENT_SAMPLES).is_ok());
    assert_eq!(DEFAULT_CURRENT_SAMPLES, 4);
}

/// A 3 × 2 × 3 field whose u is `1 + x/100 + 2·y/100 + depth/10` and v is `−u`, with one
/// missing node at (column 2, row 1, level 2).
fn linear_field() -> CurrentField {
    linear_field_with_missing_at(2 * 3 * 3 - 1)
}

fn linear_field_with_missing_at(missing: usize) -> CurrentField {
    let (x, y, depth) = (
        vec![0.0, 100.0, 300.0],
        vec![0.0, 100.0],
        vec![0.0, 10.0, 30.0],
    );
    let (mut u, mut v) = (Vec::new(), Vec::new());
    for &d in &depth {
        for &yy in &y {
            for &xx in &x {
                let value = 1.0 + xx / 100.0 + 2.0 * yy / 100.0 + d / 10.0;
                u.push(value);
                v.push(-value);
            }
        }
    }
    u[missing] = f64::NAN;
    CurrentField::new(x, y, depth, u, v).expect("valid field")
}

fn linear(x: f64, y: f64, depth: f64) -> f64 {
    1.0 + x / 100.0 + 2.0 * y / 100.0 + depth / 10.0
}

#[test]
fn field_reproduces_grid_values_and_interpolates_linear_data_exactly() {
    let f = linear_field();
    assert_eq!(f.at(100.0, 0.0, 10.0), Some([3.0, -3.0]));
    let c = f.at(150.0, 50.0, 5.0).expect("water");
    assert!(close(c[0], linear(150.0, 50.0, 5.0)) && close(c[1], -c[0]));
}

#[test]
fn fields_with_missing_values_compare_equal_to_themselves_only() {
    let f = linear_field();
    assert_eq!(f, f.clone());
    let (x, y, depth) = (f.x().to_vec(), f.y().to_vec(), f.depth().to_vec());
    let n = x.len() * y.len() * depth.len();
    let mut u: Vec<f64> = (0..n).map(|i| i as f64).collect();
    let v = u.clone();
    let other = CurrentField::new(x.clone(), y.clone(), depth.clone(), u.clone(), v.clone());
    u[3] = f64::NAN;
    let holed = CurrentField::new(x, y, depth, u, v);
    assert_ne!(other.expect("valid"), holed.expect("valid"));
    assert_ne!(f, linear_field_with_missing_at(0));
}

#[test]
fn field_refuses_any_interpolation_that_touches_a_missing_value() {
    let f = linear_field();
    // Level 2 has a missing node at (300, 100): the cell east of x = 100 on level 2, and every
    // depth between levels 1 and 2 there, has no current.
    assert_eq!(f.at(200.0, 50.0, 30.0), None);
    assert_eq!(f.at(200.0, 50.0, 20.0), None);
    assert!(f.at(200.0, 50.0, 10.0).is_some());
    // West of the missing node's cell, or exactly on the grid line x = 100, water remains.
    assert!(f.at(50.0, 50.0, 30.0).is_some());
    assert!(f.at(100.0, 50.0, 30.0).is_some());
    // Exactly on a missing node, or on the other grid lines through it.
    assert_eq!(f.at(300.0, 100.0, 30.0), None);
    assert_eq!(f.value(2, 1, 2), None);
    assert_eq!(f.value(1, 1, 2), Some([1.0 + 1.0 + 2.0 + 3.0, -7.0]));
}

#[test]
fn field_is_empty_outside_the_grid_above_the_surface_and_below_the_deepest_level() {
    let f = linear_field();
    assert_eq!(f.at(-0.1, 50.0, 5.0), None);
    assert_eq!(f.at(300.1, 50.0, 5.0), None);
    assert_eq!(f.at(50.0, 100.1, 5.0), None);
    assert_eq!(f.at(50.0, 50.0, 30.1), None);
    assert_eq!(f.at(50.0, 50.0, -0.1), None);
    assert_eq!(f.at(50.0, 50.0, f64::NAN), None);
    // The Currents view takes elevation (up): −5 m elevation is 5 m depth.
    assert_eq!(f.current([50.0, 50.0, -5.0]), f.at(50.0, 50.0, 5.0));
}

#[test]
fn field_refuses_node_depths_below_its_deepest_level() {
    let f = linear_field();
    assert_eq!(f.check_depths(0.0, 30.0), Ok(()));
    let err = f.check_depths(5.0, 65.0).expect_err("too deep");
    assert_eq!(
        err.to_string(),
        "node depths 5 … 65 m lie outside the current field's depths 0 … 30 m"
    );
    assert!(f.check_depths(-1.0, 10.0).is_err());
    assert!(f.check_depths(f64::NAN, 10.0).is_err());
}

#[test]
fn field_holds_the_shallowest_level_up_to_the_surface() {
    let x = vec![0.0, 1.0];
    let f = CurrentField::new(
        x.clone(),
        x.clone(),
        vec![2.0, 4.0],
        vec![1.0, 1.0, 1.0, 1.0, 3.0, 3.0, 3.0, 3.0],
        vec![0.0; 8],
    )
    .expect("valid");
    assert_eq!(f.at(0.5, 0.5, 0.0), Some([1.0, 0.0]));
    assert_eq!(f.at(0.5, 0.5, 3.0), Some([2.0, 0.0]));
    // One level stands for the whole column.
    let surface =
        CurrentField::new(x.clone(), x, vec![0.0], vec![0.5; 4], vec![0.25; 4]).expect("valid");
    assert_eq!(surface.at(0.5, 0.5, 250.0), Some([0.5, 0.25]));
    assert_eq!(surface.check_depths(0.0, 5000.0), Ok(()));
    assert!(close(surface.max_speed(), 0.5f64.hypot(0.25)));
}

#[test]
fn field_refuses_bad_axes_and_counts() {
    let ok = || vec![0.0, 1.0];
    let err = CurrentField::new(vec![0.0], ok(), vec![0.0], vec![0.0; 2], vec![0.0; 2]);
    assert!(err.expect_err("short").to_string().contains("axis x"));
    let err = CurrentField::new(ok(), vec![1.0, 1.0], vec![0.0], vec![0.0; 4], vec![0.0; 4]);
    assert!(
        err.expect_err("flat")
            .to_string()
            .contains("not strictly increasing")
    );
    let err = CurrentField::new(ok(), ok(), vec![-1.0], vec![0.0; 4], vec![0.0; 4]);
    assert!(
        err.expect_err("air")
            .to_string()
            .contains("above the surface")
    );
    let err = CurrentField::new(ok(), ok(), vec![0.0], vec![0.0; 3], vec![0.0; 4]);
    assert!(matches!(
        err,
        Err(CurrentError::Count {
            component: "u",
            expected: 4,
            found: 3
        })
    ));
    let err = CurrentField::new(ok(), ok(), vec![0.0], vec![0.0; 4], vec![f64::INFINITY; 4]);
    assert!(matches!(
        err,
        Err(CurrentError::NotFinite { component: "v", .. })
    ));
    let err = CurrentField::new(
        ok(),
        vec![0.0, f64::NAN],
        vec![0.0],
        vec![0.0; 4],
        vec![0.0; 4],
    );
    assert!(
        err.expect_err("nan axis")
            .to_string()
            .contains("not finite")
    );
}

fn unit(d: [f64; 3]) -> Option<[f64; 3]> {
    let n = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
    (n > 1e-3).then(|| [d[0] / n, d[1] / n, d[2] / n])
}

proptest! {
    /// Eq. (C1) solves |s ê − c| = V: the vehicle's velocity through the water has its speed.
    #[test]
    fn eq_c1_ground_speed_leaves_the_vehicle_its_own_speed_through_the_water(
        d in prop::array::uniform3(-1.0f64..1.0),
        c in prop::array::uniform2(-2.0f64..2.0),
        speed in 0.1f64..3.0,
    ) {
        let Some(e) = unit(d) else { return Ok(()) };
        if let Ok(s) = ground_speed(c, e, speed) {
            let w = [s * e[0] - c[0], s * e[1] - c[1], s * e[2]];
            let through_water = (w[0] * w[0] + w[1] * w[1] + w[2] * w[2]).sqrt();
            prop_assert!((through_water - speed).abs() <= 1e-9 * speed.max(1.0));
            prop_assert!(s > 0.0);
        }
    }

    /// Any current weaker than the vehicle is passable, and the ground speed lies within
    /// V ± |c|, so the time lies within L/(V + |c|) … L/(V − |c|).
    #[test]
    fn eq_c2_time_is_bounded_by_the_current_speed(
        a in prop::array::uniform3(-500.0f64..500.0),
        b in prop::array::uniform3(-500.0f64..500.0),
        c in prop::array::uniform2(-0.7f64..0.7),
        speed in 1.0f64..2.0,
        samples in 1usize..9,
    ) {
        let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
        let t = cost(speed, samples).segment_time(&UniformCurrent(c), a, b);
        prop_assert!(t.is_ok());
        let t = t.unwrap_or(f64::NAN);
        let drift = c[0].hypot(c[1]);
        prop_assert!(t >= length / (speed + drift) * (1.0 - 1e-12));
        prop_assert!(t <= length / (speed - drift) * (1.0 + 1e-12));
    }

    /// Reversing the segment and the current gives the same time; in a uniform current the
    /// number of pieces does not matter; in still water the time is L/V.
    #[test]
    fn eq_c2_uniform_current_laws(
        a in prop::array::uniform3(-500.0f64..500.0),
        b in prop::array::uniform3(-500.0f64..500.0),
        c in prop::array::uniform2(-1.5f64..1.5),
        speed in 0.5f64..2.0,
        samples in 1usize..9,
    ) {
        let forward = cost(speed, samples).segment_time(&UniformCurrent(c), a, b);
        let back = cost(speed, samples).segment_time(&UniformCurrent([-c[0], -c[1]]), b, a);
        let single = cost(speed, 1).segment_time(&UniformCurrent(c), a, b);
        match (forward, back, single) {
            (Ok(f), Ok(r), Ok(s)) => {
                prop_assert!((f - r).abs() <= 1e-9 * f.max(1.0));
                prop_assert!((f - s).abs() <= 1e-9 * f.max(1.0));
            }
            (Err(_), Err(_), Err(_)) => {}
            other => prop_assert!(false, "passability differs: {:?}", other),
        }
        let still = cost(speed, samples).segment_time(&UniformCurrent([0.0, 0.0]), a, b);
        let length = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
        prop_assert!(still.is_ok_and(|t| (t - length / speed).abs() <= 1e-9 * t.max(1.0)));
    }

    /// Trilinear interpolation reproduces a field linear in x, y and depth exactly, wherever
    /// it needs no missing value.
    #[test]
    fn field_is_exact_on_linear_data(
        x in 0.0f64..300.0,
        y in 0.0f64..100.0,
        depth in 0.0f64..10.0,
    ) {
        let c = linear_field().at(x, y, depth);
        prop_assert!(c.is_some());
        let [u, v] = c.unwrap_or([f64::NAN; 2]);
        prop_assert!((u - linear(x, y, depth)).abs() <= 1e-9);
        prop_assert!((v + u).abs() <= 1e-12);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(256))]

    /// The guessed cell is the binary search's, on even and uneven axes, on and between values.
    #[test]
    fn the_cell_of_a_point_is_the_binary_searchs(
        steps in proptest::collection::vec(0.1..5.0f64, 1..40),
        at in 0.0..1.0f64,
        on in proptest::bool::ANY,
        pick in 0usize..40,
    ) {
        let mut axis = vec![-3.0];
        for s in &steps {
            axis.push(axis[axis.len() - 1] + s);
        }
        let n = axis.len();
        let p = if on { axis[pick % n] } else { axis[0] + at * (axis[n - 1] - axis[0]) };
        let expected = (axis.partition_point(|&a| a <= p).max(1) - 1).min(n - 2);
        proptest::prop_assert_eq!(super::field::cell_of(&axis, p), expected);
    }
}

#[test]
fn the_cell_of_every_value_of_an_even_axis_is_the_binary_searchs() {
    for (first, step, n) in [
        (-2_792_800.0, 800.0, 90),
        (0.0, 0.1, 1000),
        (1.447e9, 3600.0, 67),
    ] {
        let axis: Vec<f64> = (0..n).map(|i| first + step * i as f64).collect();
        for i in 0..n {
            for p in [axis[i], axis[i] + 0.25 * step, axis[i] - 1e-9 * step.abs()] {
                if !(axis[0]..=axis[n - 1]).contains(&p) {
                    continue;
                }
                let expected = (axis.partition_point(|&a| a <= p).max(1) - 1).min(n - 2);
                assert_eq!(super::field::cell_of(&axis, p), expected, "{p}");
            }
        }
    }
}
