//! Tests of `relief.rs`.

use super::*;

#[test]
fn triangle_wave_is_one_at_whole_numbers_and_zero_at_halves() {
    assert_eq!(triangle(0.0), 1.0);
    assert_eq!(triangle(3.0), 1.0);
    assert_eq!(triangle(0.5), 0.0);
    assert_eq!(triangle(0.25), 0.5);
    assert_eq!(triangle(-0.25), 0.5);
}

fn ridge() -> Ridge {
    Ridge {
        centre: 10.0,
        lean: 0.0,
        half_width: 4.0,
        crest: 3000.0,
        canyon_y: 20.0,
        canyon_floor: 1000.0,
        canyon_half_width: 2.0,
    }
}

#[test]
fn ridge_height_is_a_tent_across_the_route_whose_crest_dips_into_a_v_shaped_canyon() {
    let r = ridge();
    let line = 15.0;
    // On the axis away from the canyon: the crest; half-way down the tent: half of it.
    assert_eq!(r.height(10.0, 5.0, line), 3000.0);
    assert_eq!(r.height(12.0, 5.0, line), 1500.0);
    assert_eq!(r.height(14.0, 5.0, line), 0.0);
    // In the canyon: its floor at the centre, half-way up its wall one cell off.
    assert_eq!(r.height(10.0, 20.0, line), 1000.0);
    assert_eq!(r.height(10.0, 21.0, line), 2000.0);
    assert_eq!(r.height(10.0, 22.0, line), 3000.0);
    // A leaning ridge's axis moves along the route with the lateral distance from the line.
    let leaning = Ridge { lean: 0.5, ..r };
    assert_eq!(leaning.axis(5.0, line), 5.0);
    assert_eq!(leaning.height(5.0, 5.0, line), 3000.0);
}

#[test]
fn ridges_are_a_pure_function_of_size_scale_and_seed() {
    let a = ridges(41, 37, 2100.0, 1);
    assert_eq!(a.len(), 41 * 37);
    assert!(a.iter().all(|h| h.is_finite() && *h >= 0.0));
    let again = ridges(41, 37, 2100.0, 1);
    assert!(
        a.iter()
            .zip(&again)
            .all(|(x, y)| x.to_bits() == y.to_bits())
    );
    assert_ne!(a, ridges(41, 37, 2100.0, 2));
    assert_ne!(a, ridges(41, 37, 2500.0, 1));
}

#[test]
fn ends_lie_on_the_floor_and_every_canyon_is_open_below_the_top() {
    for (planes, lateral, top) in [(41, 41, 2100.0), (60, 31, 3000.0), (201, 201, 5100.0)] {
        for seed in [0, 1, 2, 3, u64::MAX] {
            let heights = ridges(planes, lateral, top, seed);
            let mid = lateral / 2;
            for x in [0, planes - 1] {
                let h = heights[x * lateral + mid];
                assert!(
                    h <= FLOOR * top,
                    "{planes}×{lateral} seed {seed}: {h} at row {x}"
                );
            }
            let mut draws = Draws(Xoshiro256PlusPlus::seed_from_u64(seed));
            let layout = Layout::draw(planes, lateral, top, &mut draws);
            let mut sides = Vec::new();
            for r in &layout.ridges {
                let (x, y) = (r.axis(r.canyon_y, layout.line_y), r.canyon_y);
                let cell = heights[x.round() as usize * lateral + y.round() as usize];
                assert!(
                    cell < top,
                    "{planes}×{lateral} seed {seed}: canyon at {cell} m"
                );
                assert!(r.crest >= CREST.0 * top);
                sides.push(y > layout.line_y);
            }
            // Consecutive canyons lie on opposite sides of the start–goal line.
            assert!(sides.windows(2).all(|w| w[0] != w[1]), "{sides:?}");
        }
    }
}

#[test]
fn ridge_count_follows_the_planes() {
    let count = |planes| {
        let mut draws = Draws(Xoshiro256PlusPlus::seed_from_u64(1));
        Layout::draw(planes, 41, 2100.0, &mut draws).ridges.len()
    };
    assert_eq!(count(2), MIN_RIDGES);
    assert_eq!(count(41), 2);
    assert_eq!(count(201), 10);
    assert_eq!(count(10_000), MAX_RIDGES);
}
