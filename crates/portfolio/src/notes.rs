//! What a run's summary and page say besides its numbers (issue 42): every assumption
//! (given by flags, stated by the input files, or a default), what a field is, and the
//! unit of the costs.

use crate::scenario::Scenario;

/// What a field is (the summary and the page say it).
pub const FIELD_DEFINITION: &str = "a field is one realisation of the ground motion at every bridge: the model's \
     median plus a between-event residual common to all sites and within-event residuals correlated between sites \
     (the spatial correlation model); every result is a mean or a quantile over the fields";

/// The unit of every cost (the summary and the page say it).
pub const CURRENCY_NOTE: &str = "every cost (replacement_cost, the losses, retrofit_cost) is in the unit of the \
     inventory's replacement_cost column; rockfrag converts none";

/// Every assumption of a run (issue 42): the inventory's and the retrofit map's (flags
/// and `# assumption:` lines) and what the fragility files state of themselves.
pub fn assumptions(s: &Scenario) -> Vec<String> {
    let mut a = s.inventory.assumed.clone();
    a.extend(s.fragility_stated.iter().map(|(f, t)| format!("{t} (stated by {f})")));
    if s.has_losses() && s.options.cost_ratios.is_none() {
        a.push(
            "repair-cost ratios of the damage states: HAZUS-MH's bridge ratios 0.03, 0.08, 0.25, 1 (--cost-ratios)"
                .into(),
        );
    }
    a
}
