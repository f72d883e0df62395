//! The sea-state optimum on a converged spectral quadrature (SPEC section
//! 10.3): the optimiser needs a fixed set of components, so it runs on the
//! design-independent starting grid; while the optimum's estimated error is
//! above the target, the grid is converged for that design and the search
//! runs again.

use spamd_model::sea::{
    grid_error, grid_for, DiscreteSea, QuadratureGrid, SeaDragSettings, SpectralQuadrature,
    Spectrum,
};
use spamd_model::{Buoy, DepthFactor, HydroCoefficients, HydroSource};

use super::admissible::{
    optimise_admissible_from, optimise_sea_state_admissible, AdmissibleSeaOptimum, SeaLimits,
};
use super::SeaStateSettings;
use crate::error::OptimiseError;
use crate::passive::Problem;

/// Most re-optimisations on a finer grid.
const MAX_REGRIDS: usize = 4;

/// A sea-state optimum with the quadrature it was found on.
#[derive(Debug, Clone)]
pub struct ConvergedSeaOptimum {
    /// The optimum under the limits.
    pub optimum: AdmissibleSeaOptimum,
    /// The components it was found on.
    pub sea: DiscreteSea,
    /// Their coefficients.
    pub hydro: Vec<HydroCoefficients>,
    /// Estimated relative error of the optimum's mean power and variances
    /// on those components.
    pub quadrature_error_rel: f64,
    /// Re-optimisations on a finer grid (0 when the starting grid met the
    /// target).
    pub regrids: usize,
}

/// Where a sea state is solved: its spectrum, the coefficient source and
/// its range, and the quadrature settings.
#[derive(Clone, Copy)]
pub struct SpectralSea<'a> {
    /// The spectrum.
    pub spectrum: &'a Spectrum,
    /// Coefficients at any frequency of `range_rad_s`.
    pub source: &'a dyn HydroSource,
    /// The source's frequency range (`None`: any).
    pub range_rad_s: Option<(f64, f64)>,
    /// The quadrature settings (target error).
    pub quadrature: &'a SpectralQuadrature,
}

/// [`optimise_sea_state_admissible`] on a converged quadrature of `sea`
/// (module docs). Errors only for invalid input.
#[allow(clippy::too_many_arguments)]
pub fn optimise_sea_state_converged(
    buoy: &Buoy,
    sea: SpectralSea<'_>,
    drag: &SeaDragSettings,
    depth_factor: DepthFactor,
    problem: &Problem,
    settings: &SeaStateSettings,
    limits: &SeaLimits,
) -> Result<ConvergedSeaOptimum, OptimiseError> {
    let SpectralSea {
        spectrum,
        source,
        range_rad_s,
        quadrature,
    } = sea;
    // The global search on a coarse rule (2 nodes per panel, panels up to
    // a factor 2 wide), then local refinements on the converged rule.
    let coarse_rule = SpectralQuadrature {
        points_per_panel: 2,
        max_panel_ratio: 2.0,
        ..*quadrature
    };
    let coarse_grid = QuadratureGrid::initial(spectrum, &coarse_rule, range_rad_s)?;
    let coarse = optimise_sea_state_admissible(
        buoy,
        &coarse_grid.hydro(source)?,
        &coarse_grid.sea(spectrum)?,
        drag,
        depth_factor,
        problem,
        settings,
        limits,
    )?;
    let mut grid = QuadratureGrid::initial(spectrum, quadrature, range_rad_s)?;
    let mut regrids = 0;
    let mut start = coarse;
    loop {
        let d = grid.sea(spectrum)?;
        let hydro = grid.hydro(source)?;
        let o = optimise_admissible_from(
            buoy,
            &hydro,
            &d,
            drag,
            depth_factor,
            problem,
            settings,
            limits,
            Some(&start),
        )?;
        let pto = o.optimum.pto;
        let check = grid_error(&grid, buoy, source, spectrum, &pto, drag, depth_factor)?;
        if check.error_rel <= quadrature.rel_tol || regrids == MAX_REGRIDS {
            let mut o = o;
            if check.error_rel > quadrature.rel_tol && o.optimum.note.is_none() {
                o.optimum.note = Some(format!(
                    "estimated quadrature error {:.2e} above the target {:.0e} after {MAX_REGRIDS} re-grids",
                    check.error_rel, quadrature.rel_tol
                ));
            }
            return Ok(ConvergedSeaOptimum {
                optimum: o,
                sea: d,
                hydro,
                quadrature_error_rel: check.error_rel,
                regrids,
            });
        }
        regrids += 1;
        let finer = grid_for(
            buoy,
            source,
            spectrum,
            &pto,
            drag,
            depth_factor,
            quadrature,
            range_rad_s,
        )?;
        // Keep the edges of every grid so far: the next optimum may move its
        // resonances back towards an earlier design's.
        let union = finer.with_edges(grid.edges_rad_s());
        grid = if union.len() > grid.len() {
            union
        } else {
            grid.refined()
        };
        start = o;
    }
}
