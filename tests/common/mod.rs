//! Helpers shared by the integration tests.

use gelsim::model::layers::LayerGrid;
use gelsim::model::photochem::{PhotoColumn, PhotoKinetics};

/// Steady column under constant fluxes (einstein/(m²·s)), reached by repeated steps of
/// a dt so long that every step sets r to the r_∞ of its frozen fluxes. From r = 0 the
/// iterates rise monotonically to the fixed point (more SP upstream only lets more light
/// through); stops when no layer moves by more than 1e-14. Returns the column and the
/// number of steps taken.
pub fn steady_column(
    grid: &LayerGrid,
    kinetics: &PhotoKinetics,
    flux_top: f64,
    flux_bottom: f64,
) -> (PhotoColumn, usize) {
    let mut column = PhotoColumn::new(grid);
    for steps in 1..=1_000_000 {
        let before = column.sp().to_vec();
        column.step(grid, kinetics, flux_top, flux_bottom, 1e9);
        let change = before
            .iter()
            .zip(column.sp())
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        // r is O(1): 1e-14 is a few ulps, the fixed point is reached.
        if change <= 1e-14 {
            return (column, steps);
        }
    }
    panic!("column did not reach steady state");
}
