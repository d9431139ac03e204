//! The rupture: an OpenQuake NRML 0.5 `singlePlaneRupture` (magnitude, rake,
//! hypocenter, `planarSurface` with strike, dip and the four corners), and the distances
//! of the NGA-West2 models from it to each site.
//!
//! Geometry. Points are placed on a sphere of radius 6371 km (OpenQuake's
//! `EARTH_RADIUS`), depth below it, in Cartesian coordinates (OpenQuake's
//! `spherical_to_cartesian`):
//! - R_rup is the exact distance from the site to the rectangle spanned by the top edge
//!   and the down-dip direction (the corners as given, the down-dip side made
//!   orthogonal to the top edge): the point is projected onto the plane and clamped to
//!   the rectangle;
//! - R_JB is measured in the local horizontal plane (east, north) at the rupture's
//!   top-left corner, to the surface projection of the four corners (0 inside it);
//! - R_x and R_y0 are spherical, as OpenQuake's `get_rx_distance` and
//!   `get_ry0_distance` for a planar surface: R_x is the cross-track distance from the
//!   great circle through the top-left corner along the strike (the initial bearing from
//!   top-left to top-right), positive to its right, the side the fault dips to
//!   (Aki-Richards); R_y0 is zero between the great circles through the two top corners
//!   at strike + 90 degrees and the smaller cross-track distance to them outside;
//! - Z_tor is the shallower depth of the two top corners; the width is the down-dip
//!   length; the mechanism is taken from the rake as BSSA14 and OpenQuake do
//!   (strike-slip for |rake| <= 30 or >= 150, normal for -150 < rake < -30, reverse for
//!   30 < rake < 150).

use crate::error::{PortfolioError, Result, invalid, parse_err};
use rockfrag_motions::gmm::{GmmScenario, Mechanism};
use std::path::Path;

/// Earth radius of OpenQuake's geometry, km.
pub const EARTH_RADIUS_KM: f64 = 6371.0;

/// A point: longitude, latitude (degrees) and depth (km, positive down).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct GeoPoint {
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Latitude, degrees north.
    pub lat_deg: f64,
    /// Depth, km (positive down).
    pub depth_km: f64,
}

impl GeoPoint {
    fn cartesian(&self) -> [f64; 3] {
        let (lo, la) = (self.lon_deg.to_radians(), self.lat_deg.to_radians());
        let r = EARTH_RADIUS_KM - self.depth_km;
        [r * la.cos() * lo.cos(), r * la.cos() * lo.sin(), r * la.sin()]
    }
}

/// Great-circle distance between two surface positions, km (haversine on the sphere
/// of [`EARTH_RADIUS_KM`], as OpenQuake's `geodetic_distance`).
pub fn geodetic_distance_km(lon1: f64, lat1: f64, lon2: f64, lat2: f64) -> f64 {
    let (p1, p2) = (lat1.to_radians(), lat2.to_radians());
    let dp = p2 - p1;
    let dl = (lon2 - lon1).to_radians();
    let a = (dp / 2.0).sin().powi(2) + p1.cos() * p2.cos() * (dl / 2.0).sin().powi(2);
    2.0 * EARTH_RADIUS_KM * a.sqrt().min(1.0).asin()
}

/// The mechanism's name as the command line spells it (`strike-slip`, ...).
pub fn mechanism_name(m: Mechanism) -> &'static str {
    match m {
        Mechanism::StrikeSlip => "strike-slip",
        Mechanism::Normal => "normal",
        Mechanism::Reverse => "reverse",
        Mechanism::Unspecified => "unspecified",
    }
}

/// A single planar rupture.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rupture {
    /// Moment magnitude.
    pub magnitude: f64,
    /// Rake, degrees.
    pub rake_deg: f64,
    /// Strike, degrees clockwise from north (as written in the file).
    pub strike_deg: f64,
    /// Dip, degrees.
    pub dip_deg: f64,
    /// Hypocentre.
    pub hypocenter: GeoPoint,
    /// Corners: top-left, top-right, bottom-left, bottom-right.
    pub corners: [GeoPoint; 4],
    /// The file (for messages).
    pub source: String,
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Distances from a rupture to one site, km.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SiteDistances {
    /// Closest distance to the rupture plane.
    pub rrup_km: f64,
    /// Joyner-Boore distance.
    pub rjb_km: f64,
    /// Signed horizontal distance from the top edge, positive on the hanging wall.
    pub rx_km: f64,
    /// Horizontal distance beyond the ends of the top edge, along strike.
    pub ry0_km: f64,
}

/// The rupture's geometry, precomputed for distances.
#[derive(Debug, Clone)]
pub struct RuptureGeometry {
    origin: [f64; 3],
    u: [f64; 3],
    w: [f64; 3],
    n: [f64; 3],
    length_km: f64,
    width_km: f64,
    // Local horizontal frame at the top-left corner.
    east: [f64; 3],
    north: [f64; 3],
    top0: [f64; 3],
    /// Surface projection of the corners (TL, TR, BR, BL), local (east, north) km.
    polygon: [[f64; 2]; 4],
    /// (lon, lat) of the two top corners, degrees.
    top_lonlat: [[f64; 2]; 2],
    /// Initial bearing from top-left to top-right, degrees.
    strike_deg: f64,
}

impl Rupture {
    /// Reads a rupture file.
    pub fn read(path: &Path) -> Result<Rupture> {
        let text = crate::error::read_text(path)?;
        Rupture::parse(&text, &path.display().to_string())
    }

    /// Parses NRML text; `source` names it in messages.
    pub fn parse(text: &str, source: &str) -> Result<Rupture> {
        let doc = roxmltree::Document::parse(text)
            .map_err(|e| parse_err(source, e.pos().row as usize, format!("not well-formed XML: {e}")))?;
        let line = |n: roxmltree::Node| doc.text_pos_at(n.range().start).row as usize;
        let root = doc.root_element();
        if root.tag_name().name() != "nrml" {
            return Err(parse_err(
                source,
                line(root),
                format!("the root element is <{}>, not <nrml>", root.tag_name().name()),
            ));
        }
        let Some(rup) = root.children().find(|n| n.is_element()) else {
            return Err(parse_err(source, line(root), "<nrml> holds no rupture"));
        };
        let kind = rup.tag_name().name();
        if kind != "singlePlaneRupture" {
            return Err(parse_err(
                source,
                line(rup),
                format!("<{kind}>: rockfrag reads <singlePlaneRupture> (one planar surface with four corners)"),
            ));
        }
        let text_num = |n: roxmltree::Node| -> Result<f64> {
            let t = n.text().unwrap_or("").trim();
            let v: f64 = t
                .parse()
                .map_err(|_| parse_err(source, line(n), format!("<{}>: {t:?} is not a number", n.tag_name().name())))?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(parse_err(source, line(n), format!("<{}> = {t} is not finite", n.tag_name().name())))
            }
        };
        let attr = |n: roxmltree::Node, a: &str| -> Result<f64> {
            let s = n
                .attribute(a)
                .ok_or_else(|| parse_err(source, line(n), format!("<{}> has no attribute {a}", n.tag_name().name())))?;
            let v: f64 = s.trim().parse().map_err(|_| {
                parse_err(source, line(n), format!("<{}> {a}={s:?} is not a number", n.tag_name().name()))
            })?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(parse_err(source, line(n), format!("<{}> {a}={s} is not finite", n.tag_name().name())))
            }
        };
        let point = |n: roxmltree::Node| -> Result<GeoPoint> {
            Ok(GeoPoint { lon_deg: attr(n, "lon")?, lat_deg: attr(n, "lat")?, depth_km: attr(n, "depth")? })
        };
        let magnitude = text_num(need_child(rup, "magnitude", source, line(rup))?)?;
        let rake_deg = text_num(need_child(rup, "rake", source, line(rup))?)?;
        let hypocenter = point(need_child(rup, "hypocenter", source, line(rup))?)?;
        let surf = need_child(rup, "planarSurface", source, line(rup))?;
        let strike_deg = attr(surf, "strike")?;
        let dip_deg = attr(surf, "dip")?;
        let corners = [
            point(need_child(surf, "topLeft", source, line(surf))?)?,
            point(need_child(surf, "topRight", source, line(surf))?)?,
            point(need_child(surf, "bottomLeft", source, line(surf))?)?,
            point(need_child(surf, "bottomRight", source, line(surf))?)?,
        ];
        let r = Rupture { magnitude, rake_deg, strike_deg, dip_deg, hypocenter, corners, source: source.to_string() };
        r.check().map_err(|e| match e {
            PortfolioError::Invalid(m) => parse_err(source, line(rup), m),
            e => e,
        })?;
        Ok(r)
    }

    fn check(&self) -> Result<()> {
        if !(-180.0..=180.0).contains(&self.rake_deg) {
            return Err(invalid!("rake {} deg is outside -180..180", self.rake_deg));
        }
        if !(self.dip_deg > 0.0 && self.dip_deg <= 90.0) {
            return Err(invalid!("dip {} deg: need 0 < dip <= 90", self.dip_deg));
        }
        for (name, c) in ["topLeft", "topRight", "bottomLeft", "bottomRight"].iter().zip(&self.corners) {
            if c.depth_km < 0.0 {
                return Err(invalid!("<{name}> depth {} km is above the surface", c.depth_km));
            }
        }
        let [tl, tr, bl, br] = self.corners.map(|c| c.cartesian());
        if norm(sub(tr, tl)) < 1e-3 {
            return Err(invalid!("the top edge (topLeft to topRight) has no length"));
        }
        if norm(sub(bl, tl)) < 1e-3 || norm(sub(br, tr)) < 1e-3 {
            return Err(invalid!("the rupture has no width (bottom corners equal to the top ones)"));
        }
        if self.corners[2].depth_km < self.corners[0].depth_km || self.corners[3].depth_km < self.corners[1].depth_km {
            return Err(invalid!("the bottom corners are shallower than the top ones"));
        }
        Ok(())
    }

    /// Style of faulting from the rake (module docs).
    pub fn mechanism(&self) -> Mechanism {
        let r = self.rake_deg;
        if r.abs() <= 30.0 || r.abs() >= 150.0 {
            Mechanism::StrikeSlip
        } else if r < 0.0 {
            Mechanism::Normal
        } else {
            Mechanism::Reverse
        }
    }

    /// Depth to the top of the rupture, km.
    pub fn ztor_km(&self) -> f64 {
        self.corners[0].depth_km.min(self.corners[1].depth_km)
    }

    /// Precomputes the geometry (module docs).
    pub fn geometry(&self) -> RuptureGeometry {
        let [tl, tr, bl, br] = self.corners.map(|c| c.cartesian());
        let top = sub(tr, tl);
        let length_km = norm(top);
        let u = scale(top, 1.0 / length_km);
        let down = sub(bl, tl);
        let wv = sub(down, scale(u, dot(down, u)));
        let width_km = norm(wv);
        let w = scale(wv, 1.0 / width_km);
        let n = [u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]];
        let c0 = self.corners[0];
        let (lo, la) = (c0.lon_deg.to_radians(), c0.lat_deg.to_radians());
        let east = [-lo.sin(), lo.cos(), 0.0];
        let north = [-la.sin() * lo.cos(), -la.sin() * lo.sin(), la.cos()];
        let surface = |p: &GeoPoint| GeoPoint { depth_km: 0.0, ..*p }.cartesian();
        let top0 = surface(&c0);
        let local = |x: [f64; 3]| {
            let d = sub(x, top0);
            [dot(d, east), dot(d, north)]
        };
        let polygon = [
            local(surface(&self.corners[0])),
            local(surface(&self.corners[1])),
            local(surface(&self.corners[3])),
            local(surface(&self.corners[2])),
        ];
        let _ = br;
        let top_lonlat = [[c0.lon_deg, c0.lat_deg], [self.corners[1].lon_deg, self.corners[1].lat_deg]];
        RuptureGeometry {
            origin: tl,
            u,
            w,
            n,
            length_km,
            width_km,
            east,
            north,
            top0,
            polygon,
            strike_deg: azimuth_deg(top_lonlat[0], top_lonlat[1]),
            top_lonlat,
        }
    }

    /// The model inputs at one site: the distances, Z_tor, dip and mechanism.
    pub fn scenario_at(
        &self,
        g: &RuptureGeometry,
        lon_deg: f64,
        lat_deg: f64,
        vs30_m_s: f64,
    ) -> (GmmScenario, SiteDistances) {
        let d = g.distances(lon_deg, lat_deg);
        let s = GmmScenario {
            magnitude: self.magnitude,
            rrup_km: d.rrup_km,
            rjb_km: d.rjb_km.min(d.rrup_km),
            rx_km: d.rx_km,
            vs30_m_s,
            ztor_km: self.ztor_km(),
            dip_deg: self.dip_deg,
            mechanism: self.mechanism(),
        };
        (s, d)
    }
}

impl RuptureGeometry {
    /// Length of the top edge, km.
    pub fn length_km(&self) -> f64 {
        self.length_km
    }

    /// Down-dip width, km.
    pub fn width_km(&self) -> f64 {
        self.width_km
    }

    /// Distances from the rupture to a surface site (module docs).
    pub fn distances(&self, lon_deg: f64, lat_deg: f64) -> SiteDistances {
        let p = GeoPoint { lon_deg, lat_deg, depth_km: 0.0 }.cartesian();
        let d = sub(p, self.origin);
        let (a, b, c) = (dot(d, self.u), dot(d, self.w), dot(d, self.n));
        let da = a - a.clamp(0.0, self.length_km);
        let db = b - b.clamp(0.0, self.width_km);
        let rrup_km = (da * da + db * db + c * c).sqrt();
        let q = sub(p, self.top0);
        let x = [dot(q, self.east), dot(q, self.north)];
        let rjb_km = if inside(&self.polygon, x) {
            0.0
        } else {
            (0..4)
                .map(|k| segment_distance(x, self.polygon[k], self.polygon[(k + 1) % 4]))
                .fold(f64::INFINITY, f64::min)
        };
        let [tl, tr] = self.top_lonlat;
        let rx_km = cross_track_km(tl, self.strike_deg, [lon_deg, lat_deg]);
        let d1 = cross_track_km(tl, self.strike_deg + 90.0, [lon_deg, lat_deg]);
        let d2 = cross_track_km(tr, self.strike_deg + 90.0, [lon_deg, lat_deg]);
        let ry0_km = if d1.signum() == d2.signum() { d1.abs().min(d2.abs()) } else { 0.0 };
        SiteDistances { rrup_km, rjb_km, rx_km, ry0_km }
    }

    /// The surface projection (TL, TR, BR, BL) as (lon, lat) degrees, for maps.
    pub fn surface_outline(&self, r: &Rupture) -> [[f64; 2]; 4] {
        [r.corners[0], r.corners[1], r.corners[3], r.corners[2]].map(|c| [c.lon_deg, c.lat_deg])
    }
}

/// The first child element named `name`, or an error naming the parent and its line.
fn need_child<'a, 'i>(
    parent: roxmltree::Node<'a, 'i>,
    name: &str,
    source: &str,
    line: usize,
) -> Result<roxmltree::Node<'a, 'i>> {
    crate::fragility::el(parent, name)
        .ok_or_else(|| parse_err(source, line, format!("<{}> has no <{name}>", parent.tag_name().name())))
}

/// Initial bearing from `a` to `b` (lon, lat degrees), degrees clockwise from north.
pub fn azimuth_deg(a: [f64; 2], b: [f64; 2]) -> f64 {
    let (p1, p2) = (a[1].to_radians(), b[1].to_radians());
    let dl = (b[0] - a[0]).to_radians();
    let y = dl.sin() * p2.cos();
    let x = p1.cos() * p2.sin() - p1.sin() * p2.cos() * dl.cos();
    y.atan2(x).to_degrees().rem_euclid(360.0)
}

/// Signed distance of `p` from the great circle through `a` with bearing `az_deg`, km,
/// positive to its right (OpenQuake's `distance_to_arc`).
pub fn cross_track_km(a: [f64; 2], az_deg: f64, p: [f64; 2]) -> f64 {
    let d = geodetic_distance_km(a[0], a[1], p[0], p[1]) / EARTH_RADIUS_KM;
    let t = (azimuth_deg(a, p) - az_deg).to_radians();
    (d.sin() * t.sin()).asin() * EARTH_RADIUS_KM
}

fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (ab, ap) = ([b[0] - a[0], b[1] - a[1]], [p[0] - a[0], p[1] - a[1]]);
    let l2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if l2 > 0.0 { ((ap[0] * ab[0] + ap[1] * ab[1]) / l2).clamp(0.0, 1.0) } else { 0.0 };
    let (dx, dy) = (ap[0] - t * ab[0], ap[1] - t * ab[1]);
    (dx * dx + dy * dy).sqrt()
}

/// Whether `p` is inside the (convex or not) polygon (even-odd rule); a degenerate
/// polygon (vertical fault) contains nothing.
fn inside(poly: &[[f64; 2]; 4], p: [f64; 2]) -> bool {
    let mut c = false;
    for k in 0..4 {
        let (a, b) = (poly[k], poly[(k + 1) % 4]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if p[0] < x {
                c = !c;
            }
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    const VERTICAL: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<nrml xmlns="http://openquake.org/xmlns/nrml/0.5">
  <singlePlaneRupture>
    <magnitude>7.0</magnitude>
    <rake>180.0</rake>
    <hypocenter lat="0.0" lon="0.0" depth="6.0"/>
    <planarSurface strike="0.0" dip="90.0">
      <topLeft lon="0.0" lat="-0.2" depth="0.0"/>
      <topRight lon="0.0" lat="0.2" depth="0.0"/>
      <bottomLeft lon="0.0" lat="-0.2" depth="12.0"/>
      <bottomRight lon="0.0" lat="0.2" depth="12.0"/>
    </planarSurface>
  </singlePlaneRupture>
</nrml>"#;

    /// A vertical fault along the equator's meridian: a site due east at the middle has
    /// R_rup = R_JB = its distance, R_x positive (east is right of a north strike).
    #[test]
    fn vertical_fault_distances_by_hand() {
        let r = Rupture::parse(VERTICAL, "t.xml").unwrap();
        let g = r.geometry();
        let km = geodetic_distance_km(0.0, 0.0, 0.1, 0.0);
        let d = g.distances(0.1, 0.0);
        assert!((d.rrup_km - km).abs() < 0.01 * km, "{d:?} {km}");
        assert!((d.rjb_km - km).abs() < 0.01 * km);
        assert!((d.rx_km - km).abs() < 0.01 * km);
        assert_eq!(d.ry0_km, 0.0);
        let w = g.distances(-0.1, 0.0);
        assert!(w.rx_km < 0.0);
        // Beyond the north end: R_y0 = distance past the tip.
        let n = g.distances(0.0, 0.3);
        let past = geodetic_distance_km(0.0, 0.2, 0.0, 0.3);
        assert!((n.ry0_km - past).abs() < 0.01 * past, "{n:?}");
        assert!((n.rrup_km - past).abs() < 0.01 * past);
        assert_eq!(r.mechanism(), Mechanism::StrikeSlip);
        assert!((g.width_km() - 12.0).abs() < 1e-3);
    }

    #[test]
    fn malformed_files_name_element_and_line() {
        let bad = VERTICAL.replace("<rake>180.0</rake>", "<rake>x</rake>");
        let e = Rupture::parse(&bad, "r.xml").unwrap_err().to_string();
        assert!(e.starts_with("r.xml:5:") && e.contains("<rake>"), "{e}");
        let bad = VERTICAL.replace(r#"<topRight lon="0.0" lat="0.2" depth="0.0"/>"#, "");
        let e = Rupture::parse(&bad, "r.xml").unwrap_err().to_string();
        assert!(e.contains("no <topRight>"), "{e}");
        let e = Rupture::parse("<nrml><a>", "r.xml").unwrap_err().to_string();
        assert!(e.contains("not well-formed"), "{e}");
    }
}
