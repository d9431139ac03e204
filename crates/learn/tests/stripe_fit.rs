//! The multiple-stripe fragility fit against statsmodels 0.15.0 (GLM-binomial, probit
//! link, proportions with `var_weights` = trials), committed by
//! `tools/reference/stripe_fit_reference.py`, on integer and fractional counts.

use rockfrag_learn::fit_stripe_fragility;

fn reference() -> serde_json::Value {
    serde_json::from_str(include_str!("data/stripe_fit_reference.json")).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

#[test]
fn stripe_fits_equal_statsmodels() {
    let r = reference();
    for name in ["integer", "fractional"] {
        let c = &r[name];
        let fit = fit_stripe_fragility(&floats(&c["levels"]), &floats(&c["trials"]), &floats(&c["events"])).unwrap();
        let tol = 1e-7;
        approx::assert_relative_eq!(fit.median, c["median"].as_f64().unwrap(), max_relative = tol);
        approx::assert_relative_eq!(fit.beta, c["beta"].as_f64().unwrap(), max_relative = tol);
        approx::assert_relative_eq!(fit.log_likelihood, c["log_likelihood"].as_f64().unwrap(), max_relative = 1e-10);
        // The standard error of b = 1 / beta by the delta method from se(beta).
        let se_b = fit.se_beta / (fit.beta * fit.beta);
        approx::assert_relative_eq!(se_b, c["se_b"].as_f64().unwrap(), max_relative = 1e-5);
    }
}
