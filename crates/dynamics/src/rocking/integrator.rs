//! The event-driven integration of a record: full contact, uplift, the rocking phase
//! with its events, impacts and overturning (module docs, "Integration").

use super::bridge::*;
use super::events::{EVENT_LIMIT, hermite, illinois, zeno_accumulates};
use super::impact::{Landing, impact};
use super::model::{FootingTerms, Model, State};
use crate::error::{DynamicsError, Result, invalid};
use crate::fixed_base::{COLLAPSE_DRIFT, HystState, NewmarkState, Sdof, sdof_substeps};
use crate::ground::GroundMotion;
use rockfrag_motions::{NjCoefficients, STANDARD_GRAVITY_M_S2 as G, hermite_interior_peak};

/// Initial state of a rocking analysis (default: at rest in full contact).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct InitialState {
    /// Footing rotation theta, rad (non-zero starts in the rocking phase about sgn(theta)).
    pub theta_rad: f64,
    /// theta', rad/s.
    pub theta_dot_rad_s: f64,
    /// Column drift u, m.
    pub u_m: f64,
    /// u', m/s.
    pub u_dot_m_s: f64,
}

/// Runs the rocking analysis of `bridge` under `motion` from rest.
///
/// ```
/// use rockfrag_dynamics::{simulate_rocking, GroundMotion, PulseShape, RockingBridge, RockingOptions, ResponseClass};
/// // Fig. 3 testbed of the study: R = 6 m, alpha = pi/9, w_n = 12.8 rad/s, 5 % damping.
/// let bridge = RockingBridge::from_alpha_r(12.8, 0.05, std::f64::consts::PI / 9.0, 6.0).unwrap();
/// let pulse = GroundMotion::pulse(PulseShape::Cosine, 0.1 * 9.80665, 4.0).unwrap();
/// let r = simulate_rocking(&bridge, &pulse, &RockingOptions::default()).unwrap();
/// assert_eq!(r.class, ResponseClass::FullContact);
/// ```
pub fn simulate_rocking(
    bridge: &RockingBridge,
    motion: &GroundMotion,
    opts: &RockingOptions,
) -> Result<RockingResponse> {
    simulate_rocking_from(bridge, motion, opts, &InitialState::default())
}

/// Runs the rocking analysis from `init` (free rocking tests start from theta_0 != 0).
pub fn simulate_rocking_from(
    bridge: &RockingBridge,
    motion: &GroundMotion,
    opts: &RockingOptions,
    init: &InitialState,
) -> Result<RockingResponse> {
    opts.validate()?;
    for (name, v) in [
        ("theta_rad", init.theta_rad),
        ("theta_dot_rad_s", init.theta_dot_rad_s),
        ("u_m", init.u_m),
        ("u_dot_m_s", init.u_dot_m_s),
    ] {
        if !v.is_finite() {
            return Err(invalid(name, v, "the initial state must be finite"));
        }
    }
    let run = Run::new(bridge, motion, opts);
    let mut sim = Sim::start(&run, init);
    let acc = motion.accel_m_s2();
    let ag_at = |k: usize| if k <= run.n_motion { acc[k] } else { 0.0 };
    'intervals: for k in 0..run.n_motion + run.n_tail {
        let iv =
            Interval { t0: k as f64 * run.dt, t1: (k + 1) as f64 * run.dt, a0: ag_at(k), a1: ag_at(k + 1), dt: run.dt };
        let mut events = 0usize;
        while sim.t < iv.t1 - 1e-12 * run.dt {
            if events > EVENT_LIMIT {
                return Err(DynamicsError::EventChatter { time_s: sim.t, limit: EVENT_LIMIT });
            }
            let flow = if sim.pivot == 0.0 {
                sim.contact_step(&run, &iv, &mut events)
            } else {
                sim.rocking_step(&run, &iv, &mut events)
            };
            if flow == Flow::End {
                break 'intervals;
            }
        }
        if sim.t >= iv.t1 - 1e-12 * run.dt {
            sim.t = iv.t1;
        }
        if opts.record_history {
            sim.push(&run);
        }
        sim.res.end_time_s = sim.t;
    }
    Ok(sim.finish(&run))
}

/// What the analysis does after a phase step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flow {
    /// Go on.
    Continue,
    /// The analysis is over (overturned, or settled in full contact after the motion).
    End,
}

/// One record interval [t0, t1] with the ground acceleration linear across it.
#[derive(Debug, Clone, Copy)]
struct Interval {
    t0: f64,
    t1: f64,
    a0: f64,
    a1: f64,
    dt: f64,
}

impl Interval {
    /// The ground acceleration at time `tt`, m/s^2 (held at the ends outside).
    #[inline(always)]
    fn ag(&self, tt: f64) -> f64 {
        self.a0 + (self.a1 - self.a0) * ((tt - self.t0) / self.dt).clamp(0.0, 1.0)
    }
}

/// The constants of one analysis: the bridge's equations of motion, the record's
/// sampling, the step sizes and the thresholds of the events.
struct Run<'a> {
    bridge: &'a RockingBridge,
    opts: &'a RockingOptions,
    model: Model,
    alpha: f64,
    w: f64,
    zeta: f64,
    rigid: bool,
    /// Below this |theta'| an impact is a graze (re-contact without a jump), rad/s.
    recontact: f64,
    dt: f64,
    n_motion: usize,
    n_tail: usize,
    t_motion_end: f64,
    /// Full contact this long after the motion ends ends the analysis, s.
    settle: f64,
    zeno_window_s: f64,
    /// The RK4 step while rocking, s.
    h_rk: f64,
    nj_full: NjCoefficients,
    /// Damping coefficients of the full-contact and rocking phases, 1/s.
    c_full: f64,
    c_rock: f64,
    /// g b (1 + mu), the restoring side of the bound [`Run::may_lift`].
    restoring: f64,
    /// Newmark substeps of a whole record interval in full contact (the hysteretic
    /// column: the as-built SDOF's, h <= T_n / 100) and their length, s.
    nsub_nm: usize,
    h_nm: f64,
    /// The collapse drift of the hysteretic column, m.
    u_collapse: f64,
}

impl<'a> Run<'a> {
    fn new(bridge: &'a RockingBridge, motion: &GroundMotion, opts: &'a RockingOptions) -> Run<'a> {
        let alpha = bridge.alpha_rad();
        let (he, b) = (bridge.he_m, bridge.b_m);
        let w = bridge.omega_n_rad_s;
        let zeta = bridge.zeta_n;
        let zeta_r = zeta * alpha.sin();
        let rigid = opts.column == ColumnModel::Rigid;
        let col = if rigid { None } else { bridge.column_law.as_ref().map(Sdof::new) };
        let model = Model { he, b, w2: w * w, col, c_rock: 2.0 * zeta_r * w, ft: FootingTerms::of(bridge), rigid };
        let fr = bridge.fr_rad_s();
        let dt = motion.dt_s();
        let n_motion = motion.accel_m_s2().len() - 1;
        let w_c = if rigid { fr } else { (w / alpha.sin()).max(fr) };
        let nsub = ((dt * w_c / opts.omega_h).ceil() as usize).max(1);
        let restoring = G * b * (1.0 + model.ft.mu);
        let nsub_nm = sdof_substeps(w, dt);
        Run {
            bridge,
            opts,
            alpha,
            w,
            zeta,
            rigid,
            recontact: opts.recontact_factor * fr * alpha,
            dt,
            n_motion,
            n_tail: (opts.tail_s / dt).ceil() as usize,
            t_motion_end: n_motion as f64 * dt,
            settle: opts.settle_periods * bridge.tn_s(),
            zeno_window_s: opts.zeno_periods * bridge.tn_s(),
            h_rk: dt / nsub as f64,
            nj_full: NjCoefficients::new(w, zeta, dt),
            // Eq. (3) for both damping values (full contact and rocking).
            c_full: 2.0 * zeta * w,
            c_rock: 2.0 * zeta_r * w,
            restoring,
            nsub_nm,
            h_nm: dt / nsub_nm as f64,
            u_collapse: COLLAPSE_DRIFT * he,
            model,
        }
    }

    /// Eq. (3) toward pivot `s` with the column force `f` per unit mass: lift needs it
    /// positive for both damping values.
    #[inline(always)]
    fn lift(&self, f: f64, u: f64, ud: f64, s: f64, ag: f64) -> f64 {
        self.model.lift(f, u, ud, s, ag, self.c_full).min(self.model.lift(f, u, ud, s, ag, self.c_rock))
    }

    /// An immediate uplift at a re-contact needs Eq. (3) above round-off: 1e-12 g b
    /// (1 + mu). An uplift located by Illinois has Eq. (3) at zero to round-off; where
    /// the root is a tangency the flight lasts no time and lands at zero speed, and a
    /// re-lift on a round-off-positive Eq. (3) would repeat that without end.
    #[inline(always)]
    fn lift_tol(&self) -> f64 {
        1e-12 * self.restoring
    }

    /// A bound of Eq. (3) over both pivots and damping values: [`Run::lift`] > 0 for
    /// some s needs H_e (|f| + c |u'|) + g |u| + (H_e [rigid] + mu h_f / 2) |a| >
    /// g b (1 + mu), so most contact steps skip the four evaluations.
    #[inline(always)]
    fn may_lift(&self, f: f64, u: f64, ud: f64, ag: f64) -> bool {
        let m = &self.model;
        let c_max = self.c_full.max(self.c_rock);
        let column = if self.rigid { m.he * ag.abs() } else { m.he * (f.abs() + c_max * ud.abs()) + G * u.abs() };
        column + m.ft.mu * m.ft.hf2 * ag.abs() > self.restoring
    }
}

/// The state of an analysis as it runs, and the response gathered so far.
struct Sim {
    res: RockingResponse,
    impact_speeds: Vec<f64>,
    /// [theta, u, theta', u'].
    y: State,
    /// 0: full contact; otherwise the active pivot's sign.
    pivot: f64,
    t: f64,
    contact_since: f64,
    /// Derivative at the current state, valid while rocking continues without events.
    cached: Option<State>,
    /// Set when full contact resumes inside an interval: check uplift at once.
    just_recontacted: bool,
    /// Chatter: start of the current flight and the last flight times of a sequence of
    /// corner landings (module docs, "Chatter").
    flight_start: f64,
    flights: [f64; 4],
    n_flights: usize,
    /// The hysteretic column's committed state (unused by the linear column).
    col: HystState,
    /// The Newmark relative acceleration of full contact, carried from step to step
    /// (None: from equilibrium at the next contact step).
    acc: Option<f64>,
    /// A flight of no duration has just landed at zero speed (an uplift located at a
    /// tangency of Eq. (3)): the next contact substep may lift only at its end.
    hold: bool,
}

impl Sim {
    /// The state at t = 0 from `init` (the rigid column has no drift).
    fn start(run: &Run, init: &InitialState) -> Sim {
        let mut res = RockingResponse {
            class: ResponseClass::FullContact,
            u_max_m: 0.0,
            drift_ratio: 0.0,
            theta_max_rad: 0.0,
            theta_ratio: 0.0,
            impacts: 0,
            impacts_1pct: 0,
            max_impact_speed_rad_s: 0.0,
            uplift_time_s: None,
            overturn_time_s: None,
            energy_gain_impacts: 0,
            end_time_s: 0.0,
            truncated_sequences: 0,
            landings_flat: 0,
            landings_corner: 0,
            coarse_sampling: run.dt > run.bridge.tn_s() / 10.0,
            column_collapsed: false,
            history: Vec::new(),
        };
        let (u0, ud0) = if run.rigid { (0.0, 0.0) } else { (init.u_m, init.u_dot_m_s) };
        let y: State = [init.theta_rad, u0, init.theta_dot_rad_s, ud0];
        let pivot: f64 = if init.theta_rad != 0.0 { init.theta_rad.signum() } else { 0.0 };
        if pivot != 0.0 {
            res.class = ResponseClass::Rocking;
            res.uplift_time_s = Some(0.0);
            res.theta_max_rad = init.theta_rad.abs();
        }
        res.u_max_m = y[1].abs();
        let mut sim = Sim {
            res,
            impact_speeds: Vec::new(),
            y,
            pivot,
            t: 0.0,
            contact_since: 0.0,
            cached: None,
            just_recontacted: pivot == 0.0,
            flight_start: 0.0,
            flights: [0.0; 4],
            n_flights: 0,
            // The initial drift reached by loading from rest.
            col: match &run.model.col {
                Some(c) => run.model.commit(&c.hy.initial(), u0),
                None => HystState::UNUSED,
            },
            acc: None,
            hold: false,
        };
        sim.push(run);
        sim
    }

    /// Records the state in the history (when asked for).
    fn push(&mut self, run: &Run) {
        if run.opts.record_history {
            let y = &self.y;
            self.res.history.push(HistoryPoint {
                t_s: self.t,
                u_m: y[1],
                theta_rad: y[0],
                u_dot_m_s: y[3],
                theta_dot_rad_s: y[2],
                pivot: self.pivot as i8,
            });
        }
    }

    /// Back in full contact at the current time (the column keeps its motion).
    fn enter_contact(&mut self) {
        self.pivot = 0.0;
        self.y[2] = 0.0;
        self.contact_since = self.t;
        self.acc = None;
    }

    /// The column has passed the collapse drift: the analysis ends.
    fn collapse(&mut self, run: &Run) -> Flow {
        self.res.column_collapsed = true;
        self.res.u_max_m = self.res.u_max_m.max(run.u_collapse);
        self.push(run);
        self.res.end_time_s = self.t;
        Flow::End
    }

    /// Full contact, Eq. (4): the exact step to the end of the interval (the rigid
    /// column does not move), or to the uplift of Eq. (3) found inside it.
    fn contact_step(&mut self, run: &Run, iv: &Interval, events: &mut usize) -> Flow {
        if let Some(col) = &run.model.col {
            return self.contact_step_hysteretic(run, col, iv, events);
        }
        let (t, dt) = (self.t, run.dt);
        let (u0, v0) = (self.y[1], self.y[3]);
        let w2 = run.model.w2;
        let tau = iv.t1 - t;
        let full = (tau - dt).abs() <= 1e-12 * dt;
        let ag_t = iv.ag(t);
        let step = |tau: f64| -> (f64, f64) {
            if run.rigid {
                (0.0, 0.0)
            } else if (tau - dt).abs() <= 1e-12 * dt && full {
                run.nj_full.step(u0, v0, ag_t, iv.a1)
            } else {
                NjCoefficients::new(run.w, run.zeta, tau).step(u0, v0, ag_t, iv.ag(t + tau))
            }
        };
        // Immediate lift (after a re-contact inside an interval).
        let mut lifted = None;
        if self.just_recontacted {
            self.just_recontacted = false;
            for s in [1.0, -1.0] {
                if run.lift(w2 * u0, u0, v0, s, ag_t) > run.lift_tol() {
                    lifted = Some((0.0, s, u0, v0));
                }
            }
        }
        let (u1, v1) = step(tau);
        let ag1 = iv.ag(t + tau);
        if lifted.is_none() && run.may_lift(w2 * u1, u1, v1, ag1) {
            for s in [1.0, -1.0] {
                let g1 = run.lift(w2 * u1, u1, v1, s, ag1);
                if g1 > 0.0 {
                    let g0 = run.lift(w2 * u0, u0, v0, s, ag_t);
                    let tl = illinois(
                        |x| {
                            let (uu, vv) = step(x);
                            run.lift(w2 * uu, uu, vv, s, iv.ag(t + x))
                        },
                        0.0,
                        tau,
                        g0,
                        g1,
                        1e-13 * dt.max(tau),
                    );
                    let (uu, vv) = step(tl);
                    lifted = Some((tl, s, uu, vv));
                }
            }
        }
        let (tend, ue, ve) = match lifted {
            Some((tl, _, uu, vv)) => (tl, uu, vv),
            None => (tau, u1, v1),
        };
        let res = &mut self.res;
        res.u_max_m = res.u_max_m.max(ue.abs());
        if tend > 0.0 && v0 * ve < 0.0 {
            res.u_max_m = res.u_max_m.max(hermite_interior_peak(u0, v0, ue, ve, tend));
        }
        self.y[1] = ue;
        self.y[3] = ve;
        self.t += tend;
        match lifted {
            Some((_, s, _, _)) => {
                *events += 1;
                self.lift_off(run, s);
                Flow::Continue
            }
            None => self.settled(run),
        }
    }

    /// Full contact with the hysteretic column: the as-built SDOF's Newmark steps
    /// (`crate::fixed_base`, the same substeps of a whole interval and the same Newton),
    /// the uplift of Eq. (3) with the column's force checked at the end of each substep
    /// and located inside it by Illinois on the Newmark step of the trial length.
    fn contact_step_hysteretic(&mut self, run: &Run, col: &Sdof, iv: &Interval, events: &mut usize) -> Flow {
        let (t, dt) = (self.t, run.dt);
        let tau = iv.t1 - t;
        let full = (tau - dt).abs() <= 1e-12 * dt;
        let n = if full { run.nsub_nm } else { ((tau / run.h_nm) * (1.0 - 1e-12)).ceil().max(1.0) as usize };
        let h = if full { run.h_nm } else { tau / n as f64 };
        let ag_t = iv.ag(t);
        let (u0, v0) = (self.y[1], self.y[3]);
        let a0 = self.acc.unwrap_or_else(|| -ag_t - run.c_full * v0 - col.force(&self.col, u0));
        let mut cur = NewmarkState { u: u0, v: v0, a: a0, st: self.col };
        let mut lifted: Option<f64> = None;
        let hold = std::mem::take(&mut self.hold);
        if self.just_recontacted && !hold {
            self.just_recontacted = false;
            let f0 = col.force_at(&cur);
            lifted = [1.0, -1.0].into_iter().find(|&s| run.lift(f0, u0, v0, s, ag_t) > run.lift_tol());
        }
        let mut elapsed = 0.0;
        let mut j = 0;
        while lifted.is_none() && j < n {
            let ag_j =
                if full { iv.a0 + (iv.a1 - iv.a0) * (j + 1) as f64 / n as f64 } else { iv.ag(t + (j + 1) as f64 * h) };
            let Some(mut next) = col.step(&cur, h, ag_j) else {
                // The as-built SDOF stops here too (no convergence): the column has failed.
                self.y[1] = cur.u;
                self.y[3] = cur.v;
                return self.collapse(run);
            };
            let mut hj = h;
            let f1 = col.force_at(&next);
            if run.may_lift(f1, next.u, next.v, ag_j) {
                let t_j = t + elapsed;
                for s in [1.0, -1.0] {
                    let g1 = run.lift(f1, next.u, next.v, s, ag_j);
                    if g1 > 0.0 {
                        let g0 = run.lift(col.force_at(&cur), cur.u, cur.v, s, iv.ag(t_j));
                        let at = |x: f64| col.step(&cur, x, iv.ag(t_j + x));
                        let g =
                            |x: f64| at(x).map_or(-1.0, |m| run.lift(col.force_at(&m), m.u, m.v, s, iv.ag(t_j + x)));
                        let x = if hold && j == 0 {
                            h
                        } else if g0 > 0.0 {
                            0.0
                        } else {
                            illinois(g, 0.0, h, g0, g1, 1e-13 * dt)
                        };
                        if x > 0.0
                            && let Some(m) = at(x)
                        {
                            next = m;
                        } else {
                            next = cur;
                        }
                        hj = x;
                        lifted = Some(s);
                    }
                }
            }
            let res = &mut self.res;
            res.u_max_m = res.u_max_m.max(next.u.abs());
            if hj > 0.0 && cur.v * next.v < 0.0 {
                res.u_max_m = res.u_max_m.max(hermite_interior_peak(cur.u, cur.v, next.u, next.v, hj));
            }
            cur = next;
            elapsed += hj;
            j += 1;
            if cur.u.abs() > run.u_collapse {
                self.y[1] = cur.u;
                self.y[3] = cur.v;
                self.t = t + elapsed;
                return self.collapse(run);
            }
        }
        self.y[1] = cur.u;
        self.y[3] = cur.v;
        self.col = cur.st;
        self.acc = Some(cur.a);
        self.t = if lifted.is_none() { iv.t1 } else { t + elapsed };
        match lifted {
            Some(s) => {
                *events += 1;
                self.lift_off(run, s);
                Flow::Continue
            }
            None => self.settled(run),
        }
    }

    /// Lift-off toward pivot `s` at the current time.
    fn lift_off(&mut self, run: &Run, s: f64) {
        self.pivot = s;
        self.y[0] = 0.0;
        self.y[2] = 0.0;
        self.flight_start = self.t;
        self.n_flights = 0;
        if self.res.uplift_time_s.is_none() {
            self.res.uplift_time_s = Some(self.t);
            self.res.class = ResponseClass::Rocking;
        }
        self.push(run);
    }

    /// The end of a contact step without uplift: the analysis ends once in full
    /// contact `settle` after the motion.
    fn settled(&mut self, run: &Run) -> Flow {
        if self.t >= run.t_motion_end - 1e-9 * run.dt
            && self.t - self.contact_since.max(run.t_motion_end) >= run.settle - 1e-12
        {
            self.push(run);
            self.res.end_time_s = self.t;
            return Flow::End;
        }
        Flow::Continue
    }

    /// Rocking, Eqs. (1)-(2): one RK4 substep (or to the interval end), with the impact
    /// and overturning events located on its Hermite interpolant.
    fn rocking_step(&mut self, run: &Run, iv: &Interval, events: &mut usize) -> Flow {
        let (s, y, t) = (self.pivot, self.y, self.t);
        let model = &run.model;
        let mut h = run.h_rk.min(iv.t1 - t);
        let ag0 = iv.ag(t);
        let d0 = match self.cached.take() {
            Some(d) => d,
            None => model.deriv(&y, s, ag0, &self.col),
        };
        let (mut y1, mut d1);
        loop {
            let ag1 = iv.ag(t + h);
            y1 = model.rk4(&y, s, h, ag0, ag1, &d0, &self.col);
            d1 = model.deriv(&y1, s, ag1, &self.col);
            // A lift-off from rest (s theta'' > 0) whose flight is shorter than the step:
            // shorten the step until theta has left 0, so that the flight is resolved
            // instead of being taken for a graze at zero time.
            let short_flight = y[0] == 0.0 && y[2] == 0.0 && s * d0[2] > 0.0 && s * y1[0] < 0.0;
            if !short_flight || h <= 1e-9 * run.h_rk {
                break;
            }
            h *= 0.5;
        }
        let event = locate_event(run, s, &y, &d0, &y1, &d1, h);
        let (ye, he_step) = match event {
            Some((x, _)) if x * h < h => {
                let hx = x * h;
                if hx > 0.0 { (model.rk4(&y, s, hx, ag0, iv.ag(t + hx), &d0, &self.col), hx) } else { (y, 0.0) }
            }
            _ => (y1, h),
        };
        self.track_peaks(&ye, he_step);
        if event.is_none() {
            self.cached = Some(d1);
        }
        self.y = ye;
        self.t += he_step;
        self.col = model.commit(&self.col, ye[1]);
        if model.col.is_some() && ye[1].abs() > run.u_collapse {
            return self.collapse(run);
        }
        match event {
            Some((_, Event::Overturn)) => {
                self.res.class = ResponseClass::Overturned;
                self.res.overturn_time_s = Some(self.t);
                self.push(run);
                self.res.end_time_s = self.t;
                Flow::End
            }
            Some((_, Event::Impact)) => {
                *events += 1;
                self.land(run, s);
                Flow::Continue
            }
            None => Flow::Continue,
        }
    }

    /// The peaks of u and theta on a step of length `h` from the current state to `ye`
    /// (the step's end and, where a velocity changes sign, the interpolant's interior
    /// peak).
    fn track_peaks(&mut self, ye: &State, h: f64) {
        if h > 0.0 {
            let (y, res) = (&self.y, &mut self.res);
            res.u_max_m = res.u_max_m.max(ye[1].abs());
            res.theta_max_rad = res.theta_max_rad.max(ye[0].abs());
            if y[3] * ye[3] < 0.0 {
                res.u_max_m = res.u_max_m.max(hermite_interior_peak(y[1], y[3], ye[1], ye[3], h));
            }
            if y[2] * ye[2] < 0.0 {
                res.theta_max_rad = res.theta_max_rad.max(hermite_interior_peak(y[0], y[2], ye[0], ye[2], h));
            }
        }
    }

    /// The footing lands on pivot `s`'s far corner at theta = 0: a graze back to full
    /// contact, or the impact of the rule (flat, or rocking on about the new corner;
    /// a decaying sequence of corner landings ends at its accumulation point).
    fn land(&mut self, run: &Run, s: f64) {
        self.y[0] = 0.0;
        // The state just before the jump, then (below) the state after it.
        self.push(run);
        let speed = self.y[2].abs();
        if speed < run.recontact {
            // Graze: back in full contact, the column keeps its motion (after a flight of
            // no duration, the next uplift waits for the end of a contact substep).
            self.hold = self.t == self.flight_start && run.model.col.is_some();
            self.enter_contact();
            self.just_recontacted = true;
        } else {
            let (u, ud, thd) = (self.y[1], self.y[3], self.y[2]);
            let ke_before = run.model.kinetic(u, ud, thd, s);
            let imp = impact(run.bridge, run.opts.impact_rule, run.opts.column, u, ud, thd, s);
            self.res.impacts += 1;
            self.impact_speeds.push(speed);
            let ns = -s;
            let (ud_plus, thd_plus) = (imp.u_dot_m_s, imp.theta_dot_rad_s);
            let ke_after = run.model.kinetic(u, ud_plus, thd_plus, ns);
            if ke_after > ke_before * (1.0 + 1e-12) {
                self.res.energy_gain_impacts += 1;
            }
            self.y[3] = ud_plus;
            // The flight that just ended and the ratio test of a decaying sequence of
            // corner landings.
            let flight = self.t - self.flight_start;
            self.flight_start = self.t;
            let (mut truncated, mut rocks_on) = (false, false);
            if imp.landing == Landing::Corner && thd_plus.abs() >= run.recontact {
                self.flights.rotate_left(1);
                self.flights[3] = flight;
                self.n_flights += 1;
                // The remaining flights sum to less than the window: the footing is in
                // contact from their accumulation point on.
                truncated = zeno_accumulates(&self.flights, self.n_flights, run.zeno_window_s);
                rocks_on = !truncated;
            }
            if rocks_on {
                self.res.landings_corner += 1;
                self.pivot = ns;
                self.y[2] = thd_plus;
            } else {
                // Flat, too slow to rock on (below the re-contact speed), or the end of a
                // decaying sequence: full contact at once.
                self.res.landings_flat += 1;
                self.res.truncated_sequences += usize::from(truncated);
                self.n_flights = 0;
                self.enter_contact();
                self.just_recontacted = true;
            }
        }
        self.push(run);
    }

    /// The response: the peaks as ratios and the impact statistics.
    fn finish(mut self, run: &Run) -> RockingResponse {
        let res = &mut self.res;
        res.drift_ratio = res.u_max_m / run.model.he;
        res.theta_ratio = res.theta_max_rad / run.alpha;
        res.max_impact_speed_rad_s = self.impact_speeds.iter().cloned().fold(0.0, f64::max);
        res.impacts_1pct = self.impact_speeds.iter().filter(|&&v| v >= 0.01 * res.max_impact_speed_rad_s).count();
        self.res
    }
}

/// An event of the rocking phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Event {
    /// s theta reaches 0: the footing lands.
    Impact,
    /// The overturning function reaches 0.
    Overturn,
}

/// The first event on the RK4 step of length `h` from `y` (derivative `d0`) to `y1`
/// (`d1`) about pivot `s`, as a fraction of the step: impact (s theta from > 0 to <= 0,
/// or a flight shorter than the step) or overturning (O from < 0 to >= 0), each located
/// by Illinois on the Hermite interpolant.
fn locate_event(run: &Run, s: f64, y: &State, d0: &State, y1: &State, d1: &State, h: f64) -> Option<(f64, Event)> {
    let interp = |x: f64, i: usize| hermite(y[i], d0[i], y1[i], d1[i], h, x);
    let imp0 = s * y[0];
    let imp1 = s * y1[0];
    // O >= 0 needs tan|theta| >= (b - s u) / H_e: skip the trigonometry while |theta| <
    // alpha / 2 and s u < b / 2 (then tan|theta| < tan(alpha) / 2; the footing's
    // centroid, below the deck, needs a larger rotation still).
    let near = s * y1[0] > 0.5 * run.alpha || s * y1[1] > 0.5 * run.model.b;
    let (ov0, ov1) = if near {
        (run.model.overturn_fn(y[0], y[1], s), run.model.overturn_fn(y1[0], y1[1], s))
    } else {
        (-1.0, -1.0)
    };
    let mut event: Option<(f64, Event)> = None;
    if imp0 > 0.0 && imp1 <= 0.0 {
        let x = illinois(|x| s * interp(x, 0), 0.0, 1.0, imp0, imp1, 1e-14);
        event = Some((x, Event::Impact));
    } else if imp0 == 0.0 && s * d0[0] > 0.0 && imp1 < 0.0 {
        // A flight shorter than the step, from theta = 0 after a corner landing: the root
        // of s theta(x) / x, whose limit at x = 0 is s theta'(0) h > 0, excludes the start.
        let g = |x: f64| if x > 0.0 { s * interp(x, 0) / x } else { s * d0[0] * h };
        let x = illinois(g, 0.0, 1.0, g(0.0), imp1, 1e-14);
        event = Some((x, Event::Impact));
    } else if imp0 <= 0.0 && imp1 < 0.0 {
        // Started at theta = 0 at rest but fell back (a graze right after lift-off).
        event = Some((0.0, Event::Impact));
    }
    if ov0 < 0.0 && ov1 >= 0.0 {
        let x = illinois(|x| run.model.overturn_fn(interp(x, 0), interp(x, 1), s), 0.0, 1.0, ov0, ov1, 1e-14);
        if event.is_none_or(|(xe, _)| x < xe) {
            event = Some((x, Event::Overturn));
        }
    }
    event
}
