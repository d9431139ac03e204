//! Scenario runs checked against closed forms and invariants: the mean damage of an
//! uncorrelated site against the lognormal convolution, the sample correlation of the
//! within-event residuals against Jayaram-Baker (2009), determinism across threads and
//! shards, and the bad inputs refused before any work.

use rockfrag_portfolio::correlation::{SpatialModel, jb2009_range_km};
use rockfrag_portfolio::rupture::Rupture;
use rockfrag_portfolio::scenario::Grouping;
use rockfrag_portfolio::{FragilitySet, Inventory, InventoryDefaults, Partial, Scenario, ScenarioOptions};

const RUPTURE: &str = include_str!("data/hayward_m7.xml");

/// One PGV function, four states, no clipping (medians in cm/s as OpenQuake writes them).
fn fragility() -> FragilitySet {
    let f = r#"<nrml xmlns="http://openquake.org/xmlns/nrml/0.5"><fragilityModel id="t" assetCategory="buildings" lossCategory="structural">
<description>t</description><limitStates>slight moderate extensive complete</limitStates>
<fragilityFunction id="b" format="continuous" shape="logncdf"><imls imt="PGV"/>
<params ls="slight" mean="20" stddev="12"/><params ls="moderate" mean="40" stddev="20"/>
<params ls="extensive" mean="70" stddev="30"/><params ls="complete" mean="120" stddev="50"/></fragilityFunction>
</fragilityModel></nrml>"#;
    let mut s = FragilitySet::default();
    s.add_nrml(f, "t.xml").unwrap();
    s
}

fn inventory(rows: &[(f64, f64)]) -> Inventory {
    let mut t = String::from("id,lon,lat,vs30_m_s,taxonomy,replacement_cost\n");
    for (k, (lon, lat)) in rows.iter().enumerate() {
        t += &format!("b{k},{lon},{lat},400,b,1000\n");
    }
    Inventory::parse(&t, "inv.csv", &InventoryDefaults::default()).unwrap()
}

fn scenario(rows: &[(f64, f64)], o: ScenarioOptions) -> Scenario {
    Scenario::prepare(inventory(rows), Rupture::parse(RUPTURE, "r.xml").unwrap(), &fragility(), None, o).unwrap()
}

/// E[P(LS)] over fields at one site = Phi((ln median_IM - ln theta) / sqrt(beta^2 +
/// sigma^2)), the lognormal convolution in closed form (no truncation, no clipping).
#[test]
fn mean_damage_matches_the_closed_form() {
    let o = ScenarioOptions { fields: 40_000, correlation: SpatialModel::None, seed: 3, ..Default::default() };
    let s = scenario(&[(-122.05, 37.65), (-122.3, 37.9)], o);
    let p = s.run().unwrap();
    let ex = p.mean_exceedance(40_000, 4);
    let f = &fragility().functions["b"];
    for (i, got) in ex[0].iter().enumerate() {
        let (mu, tau, phi) = s.site_model(0, i);
        for (k, ls) in f.states.iter().enumerate() {
            let sd = (ls.beta * ls.beta + tau * tau + phi * phi).sqrt();
            let want = rockfrag_portfolio::normal::phi((mu - ls.median.ln()) / sd);
            // Standard error of the field mean: the between-event term is one draw per
            // field, so at most sqrt(p(1-p)/F).
            let se = (want * (1.0 - want) / 40_000.0).sqrt();
            assert!((got[k] - want).abs() < 4.0 * se, "bridge {i} LS{k}: {} against {want}", got[k]);
        }
    }
}

/// The sample correlation of within-event residuals between pairs of sites 1, 5, 20 and
/// 50 km apart against exp(-3h/b) (b = 25.7 km for PGV), and zero without correlation.
#[test]
fn within_event_correlation_follows_jb2009() {
    let km_lon = 111.195 * 37.7f64.to_radians().cos();
    let gaps = [1.0, 5.0, 20.0, 50.0];
    let mut rows = Vec::new();
    for (k, g) in gaps.iter().enumerate() {
        let lat = 37.2 + 0.3 * k as f64;
        rows.push((-121.0, lat));
        rows.push((-121.0 + g / km_lon, lat));
    }
    let o = ScenarioOptions { fields: 12_800, seed: 11, ..Default::default() };
    let s = scenario(&rows, o.clone());
    let b = jb2009_range_km(1.0, false);
    let mut xs = vec![Vec::new(); rows.len()];
    for blk in 0..s.blocks() {
        let (eps, _) = s.block_residuals(blk);
        for (i, x) in xs.iter_mut().enumerate() {
            x.extend((0..eps[0].ncols()).map(|e| eps[0][(s.nodes.of_site[i], e)]));
        }
    }
    let corr = |a: &[f64], c: &[f64]| {
        let n = a.len() as f64;
        let (ma, mc) = (a.iter().sum::<f64>() / n, c.iter().sum::<f64>() / n);
        let cov: f64 = a.iter().zip(c).map(|(x, y)| (x - ma) * (y - mc)).sum();
        let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
        let vc: f64 = c.iter().map(|y| (y - mc).powi(2)).sum();
        cov / (va * vc).sqrt()
    };
    for (k, g) in gaps.iter().enumerate() {
        let want = (-3.0 * g / b).exp();
        let got = corr(&xs[2 * k], &xs[2 * k + 1]);
        // Standard error of a sample correlation: (1 - r^2) / sqrt(n).
        let se = (1.0 - want * want) / (12_800f64).sqrt();
        assert!((got - want).abs() < 4.0 * se + 0.002, "{g} km: {got} against {want}");
    }
    let none = scenario(&rows, ScenarioOptions { correlation: SpatialModel::None, ..o });
    let (eps, _) = none.block_residuals(0);
    let (a, c): (Vec<f64>, Vec<f64>) = (0..eps[0].ncols()).map(|e| (eps[0][(0, e)], eps[0][(1, e)])).unzip();
    assert!(corr(&a, &c).abs() < 0.35, "independent sites");
}

fn bay_sites(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|k| (-122.4 + 0.6 * ((k * 37) % 101) as f64 / 101.0, 37.4 + 0.6 * ((k * 53) % 97) as f64 / 97.0))
        .collect()
}

/// One thread or two, one process or shards merged in any order: the same bytes.
#[test]
fn threads_and_shards_give_identical_results() {
    let o = ScenarioOptions { fields: 1000, seed: 5, truncation: Some(3.0), ..Default::default() };
    let s = scenario(&bay_sites(150), o);
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap().install(|| s.run().unwrap());
    let two = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap().install(|| s.run().unwrap());
    assert_eq!(one, two);
    let nb = s.blocks();
    let parts = vec![
        s.run_blocks(5..nb, None, &|_| {}).unwrap(),
        s.run_blocks(0..2, None, &|_| {}).unwrap(),
        s.run_blocks(2..5, None, &|_| {}).unwrap(),
    ];
    let merged = Partial::merge(parts).unwrap();
    assert_eq!(serde_json::to_string(&merged).unwrap(), serde_json::to_string(&one).unwrap());
    // A missing shard is named.
    let e =
        Partial::merge(vec![s.run_blocks(0..2, None, &|_| {}).unwrap(), s.run_blocks(3..nb, None, &|_| {}).unwrap()])
            .unwrap_err()
            .to_string();
    assert!(e.contains("do not join"), "{e}");
    // Truncation: every independent normal within +-3, so eta too.
    let (_, eta) = s.block_residuals(0);
    assert!(eta[0].iter().all(|x| x.abs() <= 3.0));
}

/// The grid approximation against the exact factor: the correlation it imposes on
/// 1500 Bay-Area-like sites (noise-free, `grid_error`), and a run of each (the spread
/// over fields of the number of bridges at or beyond `extensive` agrees within Monte
/// Carlo error). The figures are quoted in BENCHMARKS.md.
#[test]
fn grid_approximation_error_is_small() {
    let sites = bay_sites(1500);
    let ll: Vec<[f64; 2]> = sites.iter().map(|(a, b)| [*a, *b]).collect();
    let e1 = rockfrag_portfolio::correlation::grid_error(&ll, 1.0, 1.0, false);
    let e2 = rockfrag_portfolio::correlation::grid_error(&ll, 2.0, 1.0, false);
    assert!(e1.rms < e2.rms && e1.max_abs < 0.2, "{e1:?} {e2:?}");
    assert!((e1.mean_variance_ratio - 1.0).abs() < 0.01, "{e1:?}");
    let o = ScenarioOptions { fields: 6400, seed: 9, ..Default::default() };
    // 400 sites in a 12 km square near the rupture: many share a 1 km cell.
    let dense: Vec<(f64, f64)> =
        sites[..400].iter().map(|(x, y)| (-122.1 + (x + 122.4) / 4.5, 37.6 + (y - 37.4) / 5.0)).collect();
    let exact = scenario(&dense, ScenarioOptions { grouping: Grouping::Exact, ..o.clone() });
    let grid = scenario(&dense, ScenarioOptions { grouping: Grouping::Grid { cell_km: 1.0 }, ..o });
    assert!(grid.nodes.len() < exact.nodes.len() / 2, "{} nodes", grid.nodes.len());
    let sd = |s: &Scenario| {
        let p = s.run().unwrap();
        let x: Vec<f64> = p.events.iter().map(|e| e.at_or_beyond[0][2]).collect();
        rockfrag_portfolio::stats::Moments::of(&x)
    };
    let (a, b) = (sd(&exact), sd(&grid));
    // Independent samples of 6400 fields: the mean to 4 standard errors, the standard
    // deviation to 8 % (its sampling error is about 2 % for these skewed counts).
    assert!((b.mean - a.mean).abs() < 4.0 * a.std * (2.0 / 6400.0f64).sqrt(), "exact {a:?}, grid {b:?}");
    assert!((b.std / a.std - 1.0).abs() < 0.08, "exact {a:?}, grid {b:?}");
}

#[test]
fn bad_inputs_are_refused_by_name() {
    let r = || Rupture::parse(RUPTURE, "r.xml").unwrap();
    let inv = |t: &str| Inventory::parse(t, "inv.csv", &InventoryDefaults::default());
    // A taxonomy with no function: the row is named.
    let i = inv("id,lon,lat,vs30_m_s,taxonomy\nb0,-122,37.6,400,b\nb1,-122,37.7,400,HWB5\n").unwrap();
    let e = Scenario::prepare(i, r(), &fragility(), None, ScenarioOptions::default()).unwrap_err().to_string();
    assert!(e.contains("inv.csv:3") && e.contains("\"HWB5\""), "{e}");
    // A site outside the model's range: bridge, line and value named.
    let i = inv("id,lon,lat,vs30_m_s,taxonomy\nb0,-122,37.6,120,b\n").unwrap();
    let e = Scenario::prepare(i, r(), &fragility(), None, ScenarioOptions::default()).unwrap_err().to_string();
    assert!(e.contains("inv.csv:2: bridge b0") && e.contains("150-1500"), "{e}");
    // Fields = 0, an empty inventory, a duplicated id, a bad number.
    let i = inv("id,lon,lat,vs30_m_s,taxonomy\nb0,-122,37.6,400,b\n").unwrap();
    let e =
        Scenario::prepare(i, r(), &fragility(), None, ScenarioOptions { fields: 0, ..Default::default() }).unwrap_err();
    assert!(e.to_string().contains("--fields 0"), "{e}");
    assert!(inv("id,lon,lat,vs30_m_s,taxonomy\n").unwrap_err().to_string().contains("no bridges"));
    let e = inv("id,lon,lat,vs30_m_s,taxonomy\nb0,-122,37.6,400,b\nb0,-122,37.7,400,b\n").unwrap_err().to_string();
    assert!(e.contains("inv.csv:3") && e.contains("twice"), "{e}");
    let e = inv("id,lon,lat,vs30_m_s,taxonomy\nb0,-122,x,400,b\n").unwrap_err().to_string();
    assert!(e.contains("inv.csv:2") && e.contains("`lat`"), "{e}");
}

/// Two IMTs (PGV and SA(1.0 s)): at one site their within-event and between-event
/// residuals are correlated by Bradley (2012), 0.786 at 1 s (one JB2009 range, 25.7
/// km, for both: the spatial factors are equal).
#[test]
fn two_imts_are_cross_correlated() {
    let mut set = fragility();
    let sa = r#"<nrml xmlns="http://openquake.org/xmlns/nrml/0.5"><fragilityModel id="s" assetCategory="buildings" lossCategory="structural">
<description>s</description><limitStates>slight moderate extensive complete</limitStates>
<fragilityFunction id="s" format="continuous" shape="logncdf"><imls imt="SA(1.0)"/>
<params ls="slight" mean="0.2" stddev="0.1"/><params ls="moderate" mean="0.4" stddev="0.2"/>
<params ls="extensive" mean="0.7" stddev="0.3"/><params ls="complete" mean="1.2" stddev="0.5"/></fragilityFunction>
</fragilityModel></nrml>"#;
    set.add_nrml(sa, "s.xml").unwrap();
    let t = "id,lon,lat,vs30_m_s,taxonomy\nb0,-122.0,37.6,400,b\nb1,-122.0,37.6,400,s\nb2,-122.2,37.8,400,s\n";
    let inv = Inventory::parse(t, "inv.csv", &InventoryDefaults::default()).unwrap();
    let o = ScenarioOptions { fields: 12_800, seed: 4, ..Default::default() };
    let s = Scenario::prepare(inv, Rupture::parse(RUPTURE, "r.xml").unwrap(), &set, None, o).unwrap();
    assert_eq!(s.imts().len(), 2);
    let (mut w, mut b) = (Vec::new(), Vec::new());
    for blk in 0..s.blocks() {
        let (eps, eta) = s.block_residuals(blk);
        let node = s.nodes.of_site[0];
        assert_eq!(node, s.nodes.of_site[1]);
        w.extend((0..eps[0].ncols()).map(|e| (eps[0][(node, e)], eps[1][(node, e)])));
        b.extend(eta[0].iter().zip(&eta[1]).map(|(x, y)| (*x, *y)));
    }
    let corr = |v: &[(f64, f64)]| {
        let n = v.len() as f64;
        let (ma, mb) = (v.iter().map(|p| p.0).sum::<f64>() / n, v.iter().map(|p| p.1).sum::<f64>() / n);
        let c: f64 = v.iter().map(|p| (p.0 - ma) * (p.1 - mb)).sum();
        c / (v.iter().map(|p| (p.0 - ma).powi(2)).sum::<f64>() * v.iter().map(|p| (p.1 - mb).powi(2)).sum::<f64>())
            .sqrt()
    };
    let want = rockfrag_portfolio::correlation::bradley_2012_pgv(1.0);
    let se = (1.0 - want * want) / 12_800f64.sqrt();
    assert!((corr(&w) - want).abs() < 4.0 * se, "within {} against {want}", corr(&w));
    assert!((corr(&b) - want).abs() < 4.0 * se, "between {} against {want}", corr(&b));
}

/// A scenario prepared for outputs only has the same fingerprint (so merged shards are
/// accepted) and refuses to make fields without its correlation factor.
#[test]
fn prepared_for_outputs_makes_no_fields() {
    let o = ScenarioOptions { fields: 300, ..Default::default() };
    let r = || Rupture::parse(RUPTURE, "r.xml").unwrap();
    let full = Scenario::prepare(inventory(&bay_sites(20)), r(), &fragility(), None, o.clone()).unwrap();
    let out = Scenario::prepare_for_outputs(inventory(&bay_sites(20)), r(), &fragility(), None, o).unwrap();
    assert_eq!(full.fingerprint, out.fingerprint);
    let p = full.run().unwrap();
    let a = rockfrag_portfolio::ScenarioResult::new(&full, &p).unwrap();
    let b = rockfrag_portfolio::ScenarioResult::new(&out, &p).unwrap();
    assert_eq!(
        rockfrag_portfolio::output::damage_by_event(&full, &a, 0),
        rockfrag_portfolio::output::damage_by_event(&out, &b, 0)
    );
    assert!(out.run().unwrap_err().to_string().contains("outputs only"));
}
