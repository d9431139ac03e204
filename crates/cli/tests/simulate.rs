//! `rockfrag simulate`: the contact rule's output and the footing's bad input.
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_rockfrag");

fn simulate(extra: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .args(["simulate", "--omega-n", "12.8", "--zeta", "0.05", "--alpha", "0.349", "--size-r", "6", "--json"])
        .args(extra)
        .output()
        .unwrap()
}

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn contact_is_the_default_and_counts_its_landings() {
    // Fig. 3 testbed, a rocking pulse: every landing of the massless footing is flat.
    let v = json(&simulate(&["--pulse", "cosine", "--ap", "5.88", "--wp", "8"]));
    assert_eq!(v["impact_rule"], "contact");
    assert_eq!(v["class"], "rocking");
    let flat = v["landings_flat"].as_u64().unwrap();
    assert!(flat >= 1);
    assert_eq!(v["landings_corner"], 0);
    assert_eq!(v["impacts"].as_u64().unwrap(), flat);
    // Housner's rule lands on the corner.
    let r = json(&simulate(&["--pulse", "cosine", "--ap", "5.88", "--wp", "8", "--impact-rule", "rigid"]));
    assert!(r["landings_corner"].as_u64().unwrap() >= 1);
}

#[test]
fn full_contact_has_zero_peak_rotation_not_null() {
    let v = json(&simulate(&["--pulse", "cosine", "--ap", "0.98", "--wp", "4"]));
    assert_eq!(v["class"], "full_contact");
    assert_eq!(v["theta_max_rad"].as_f64(), Some(0.0));
    assert_eq!(v["theta_ratio"].as_f64(), Some(0.0));
    assert!(v["overturn_time_s"].is_null());
}

#[test]
fn bad_footings_are_clear_errors() {
    for (args, needle) in [
        (vec!["--footing-mass-ratio", "-0.2", "--footing-height", "1"], "-0.2"),
        (vec!["--footing-mass-ratio", "0.1", "--footing-height", "0"], "height"),
        (vec!["--footing-mass-ratio", "0.1"], "--footing-height"),
        (vec!["--footing-mass-ratio", "0.1", "--footing-height", "1", "--footing-inertia-ratio", "-1"], "inertia"),
    ] {
        let mut a = vec!["--pulse", "cosine", "--ap", "5.88", "--wp", "8"];
        a.extend(args);
        let o = simulate(&a);
        assert!(!o.status.success());
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains(needle) && !e.contains("panicked"), "{e}");
    }
    // A footing without --footing-inertia-ratio is the documented uniform block
    // 2b x h_f: I_f / m = m_f / m ((2b)^2 + h_f^2) / 12 with b = R sin(alpha), so giving
    // that inertia explicitly gives the same analysis, bit for bit.
    let pulse = ["--pulse", "cosine", "--ap", "5.88", "--wp", "8"];
    let with = |extra: &[&str]| {
        let mut a = pulse.to_vec();
        a.extend(extra);
        json(&simulate(&a))
    };
    let block = with(&["--footing-mass-ratio", "0.05", "--footing-height", "1"]);
    let b = 6.0 * 0.349f64.sin();
    let inertia = format!("{}", 0.05 * (4.0 * b * b + 1.0) / 12.0);
    let explicit =
        with(&["--footing-mass-ratio", "0.05", "--footing-height", "1", "--footing-inertia-ratio", inertia.as_str()]);
    assert_eq!(block, explicit);
    // ... and the footing's mass and inertia change the response of the massless model.
    let massless = with(&[]);
    assert_eq!(massless["class"], "rocking");
    assert_ne!(block["u_max_m"], massless["u_max_m"]);
    assert_ne!(block["theta_max_rad"], massless["theta_max_rad"]);
}
