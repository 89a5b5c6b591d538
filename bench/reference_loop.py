"""A tight plain-float loop of the default control step, for the offline-speed comparison (issue 15).

``reference_run(config)`` runs the same step as ``core.loop.RigLoop`` with the default law on an ideal
bench (scheduled impedance + RLS estimator + tare + contact detection, RBF observer, command filter +
adaptive backstepping, RK4 plant), written as one function over local floats: no objects, no dataclasses,
no calls per stage. It leaves out what is protection, not control: the safety supervisor and the sample and
input validity checks (they never act in a normal run, so the trajectory is the same). It reads the same
parameter objects and follows the same arithmetic in the same order, so it gives the same numbers as the
core: ``bench/offline_speed.py`` checks that (to rounding) before it times both.

It covers the static valve, ideal sensors, no faults, the backstepping inner law and the scheduled outer law;
``check_supported`` refuses anything else with a reason.
"""

from __future__ import annotations

import math
import time

from hydraulic_loading.core.config import RigConfig
from hydraulic_loading.core.control.force.controller import TARE_GROSS, TARE_MIN_SAMPLES
from hydraulic_loading.core.control.position.command import _zoh
from hydraulic_loading.core.control.position.observer import discrete_observer
from hydraulic_loading.core.control.spectra import build_spectrum
from hydraulic_loading.core.params import series_stiffness


def check_supported(config: RigConfig) -> None:
    """Raise ValueError when the reference does not implement this configuration."""
    why = []
    if not config.sensors.ideal:
        why.append("sensors are not ideal")
    if not config.valve.static:
        why.append("the valve is not static")
    if config.fault.kind != "none":
        why.append("a fault is injected")
    if config.outer.damping_mode != "scheduled" or config.estimator.method not in ("auto", "rls"):
        why.append("the outer law is not scheduled + RLS")
    if config.inner.resolved_law != "backstepping":
        why.append("the inner law is not backstepping")
    if config.plant.disturbance_amplitude and config.plant.disturbance_frequency <= 0.0:
        why.append("a constant disturbance is not modelled here")
    if config.outer.harmonic.tracking_gain < config.outer.harmonic.gain:
        why.append("the cyclic compensation's falling learning rate (outer.harmonic.tracking_gain) is not modelled here")
    if config.outer.hold.bandwidth_scale != 1.0 or config.outer.hold.tracking_bandwidth > 0.0:
        why.append("the static programme's hold (outer.hold.bandwidth_scale, outer.hold.tracking_bandwidth) is not "
                   "modelled here")
    if why:
        raise ValueError("reference loop: unsupported configuration (" + ", ".join(why) + ")")


def reference_run(config: RigConfig, steps: int | None = None) -> tuple[list[float], float]:
    """Run ``steps`` control periods (default: the run's); returns (true contact force F_1 at each sample, wall s)."""
    check_supported(config)
    cp, op, ep, ip, ob = config.plant, config.outer, config.estimator, config.inner, config.observer
    dt = config.run.control_period
    n_steps = config.run.steps if steps is None else steps
    spectrum = build_spectrum(config.spectrum)
    derivs = spectrum.derivatives
    cyclic, gamma, n_harm = spectrum.cyclic, config.outer.harmonic.gain, config.outer.harmonic.count
    cyc_key, h_cos, h_sin = None, [0.0] * n_harm, [0.0] * n_harm
    sqrt, exp, sin, ceil = math.sqrt, math.exp, math.sin, math.ceil

    # plant constants and state
    area, damping, inv_m = cp.piston_area, cp.viscous_damping, 1.0 / cp.piston_mass
    supply, vgain, leak = cp.supply_pressure, cp.valve_flow_gain, cp.leakage_coefficient
    c_p = 4.0 * cp.bulk_modulus / cp.total_volume
    q_amp = -cp.piston_mass * cp.total_volume / (4.0 * cp.piston_area * cp.bulk_modulus) * cp.disturbance_amplitude
    w_d = 2.0 * math.pi * cp.disturbance_frequency
    p_mean = 0.5 * (cp.supply_pressure + cp.return_pressure)
    u_lim_plant = cp.valve_input_limit
    n_sub = max(1, ceil(dt / cp.max_substep - 1e-9))
    h = dt / n_sub
    hh, h6 = 0.5 * h, h / 6.0
    xp, vp, pl = cp.initial_position, 0.0, 0.0
    x_e = cp.contact_position
    k_sea, k_1, k_step, t_step = cp.sea_stiffness, cp.specimen_stiffness, cp.stiffness_step_value, cp.stiffness_step_time
    deg_start, deg_rate = cp.stiffness_degradation_start, cp.stiffness_degradation_rate

    def stiffness(t: float) -> float:
        k = k_step if t >= t_step else k_1
        if t > deg_start:
            k = max(0.01 * k, k - deg_rate * (t - deg_start))
        return series_stiffness(k_sea, k)

    # tare and contact detection
    tare_time, tare_frozen = op.tare.time, op.tare.time <= 0.0
    tare_n, tare_off, tare_m2, tare_t, sigma = 0, 0.0, 0.0, 0.0, op.tare.noise_floor
    c_thr, c_sig, c_pers = ep.contact_force_threshold, ep.contact_sigmas, ep.contact_persistence
    in_contact, c_count = False, 0

    # RLS
    x_ref = ep.initial_contact_position
    k_fit = k_out = ep.initial_stiffness
    xe_hat = ep.initial_contact_position
    b = 0.0
    noise_var = ep.rls_noise_floor ** 2
    p0k, p0b = ep.rls_stiffness_prior ** 2, ep.rls_force_prior ** 2
    p00, p01, p10, p11 = p0k, 0.0, 0.0, p0b
    innov, since_reset, last_post = 0.0, 0.0, 0.0
    floor2 = ep.rls_noise_floor ** 2
    a_rls = min(1.0, dt / ep.rls_change_time)
    lam_mem = max(0.0, 1.0 - dt / ep.rls_memory)
    k_min, k_max = ep.stiffness_min, ep.stiffness_max
    nv_a = min(1.0, dt / 0.02)

    # scheduled impedance
    e = e_dot = i_pos = err_rate = 0.0
    prev_err: float | None = None
    command: float | None = None
    tau_r = op.error_rate_time_constant
    v_app, a_app = op.scheduled.approach_speed, op.scheduled.approach_deceleration
    v_load = min(v_app, op.scheduled.loading_speed)  # in contact
    brake = v_app * v_app / (2.0 * a_app) + v_app * dt
    ffwd = op.reference_feedforward

    # observer
    n_rbf = ob.nodes_per_axis
    vr, ar = ob.velocity_range, ob.acceleration_range
    v_c = [0.0] if n_rbf == 1 else [-vr + 2.0 * vr * i / (n_rbf - 1) for i in range(n_rbf)]
    a_c = [0.0] if n_rbf == 1 else [-ar + 2.0 * ar * i / (n_rbf - 1) for i in range(n_rbf)]
    wv, wa = 2.0 * vr / max(n_rbf - 1, 1), 2.0 * ar / max(n_rbf - 1, 1)
    inv_v, inv_a = 1.0 / (2.0 * wv * wv), 1.0 / (2.0 * wa * wa)
    l0 = ob.bandwidth
    eta = ob.learning_rate_scale * l0**4
    ob_gain, ob_leak, ob_ps = config.nominal.input_gain, ob.leakage_rate, config.nominal.supply_pressure
    # the sampled-data observer's matrices (designed once for the period, as core.control.position.observer does)
    obs_phi, obs_gamma, obs_gain = discrete_observer(ob, config.nominal, dt)
    (o11, o12, o13), (o21, o22, o23), (o31, o32, o33) = obs_phi
    (b1o, b2o, b3o), (l1o, l2o, l3o) = obs_gamma, obs_gain
    weights = [0.0] * (n_rbf * n_rbf)
    x1 = x2 = x3 = 0.0
    obs_first = True
    last_u = last_pl = 0.0

    # command filter + backstepping
    ph, gm = _zoh(ip.command_filter_bandwidth, dt)
    (f00, f01, f02, f03), (f10, f11, f12, f13), (f20, f21, f22, f23), (f30, f31, f32, f33) = ph
    (m00, m01, m02, m03), (m10, m11, m12, m13), (m20, m21, m22, m23), (m30, m31, m32, m33) = gm
    s0 = s1 = s2 = s3 = 0.0
    in_first = True
    k1, k2, k3 = ip.k_1, ip.k_2, ip.k_3
    beta_1, beta_2, delta_1 = ip.beta_1_initial, ip.beta_2_initial, 0.0
    b1lo, b1hi, b2lo, b2hi = ip.beta_1_min, ip.beta_1_max, ip.beta_2_min, ip.beta_2_max
    gam1, gam2, lam1, p1 = ip.gamma_1, ip.gamma_2, ip.lambda_1, config.nominal.input_gain
    in_ps, u_lim = config.nominal.supply_pressure, ip.valve_input_limit
    in_floor = 0.01 * in_ps

    forces = [0.0] * n_steps
    t_wall = time.perf_counter()
    for k in range(n_steps):
        t = k * dt
        # 1. sample (ideal sensors): x_p, F_1, P_A, P_B
        k_m = stiffness(t)
        f_true = k_m * (xp - x_e) if xp > x_e else 0.0
        forces[k] = f_true
        pa, pb = p_mean + 0.5 * pl, p_mean - 0.5 * pl
        x = xp
        # 2. outer: tare, contact, RLS, scheduled impedance
        force = f_true - tare_off
        on = c_thr if c_thr > c_sig * sigma else c_sig * sigma
        judging = tare_frozen or tare_n >= TARE_MIN_SAMPLES  # core/control/force/controller.py: the tare's warm-up
        if judging:
            crossing = force < 0.5 * on if in_contact else force > on
            c_count = c_count + 1 if crossing else 0
            if c_count >= c_pers:
                in_contact, c_count = not in_contact, 0
        if not tare_frozen:
            if in_contact:
                tare_frozen = True
            elif (abs(force) < on if judging else
                  tare_n < 2 or abs(force) < TARE_GROSS * (c_thr if c_thr > c_sig * max(sigma, c_thr) else
                                                           c_sig * max(sigma, c_thr))):
                tare_n += 1
                d = f_true - tare_off
                tare_off += d / tare_n
                tare_m2 += d * (f_true - tare_off)
                var = tare_m2 / (tare_n - 1) if tare_n > 1 else 0.0
                sd = sqrt(var)
                sigma = sd if sd > op.tare.noise_floor else op.tare.noise_floor
                tare_t += dt
                if tare_t >= tare_time:
                    tare_frozen = True
        if ffwd:
            f_r, fr1, fr2, fr3 = derivs(t)
        else:
            f_r, fr1, fr2, fr3 = spectrum.value(t), 0.0, 0.0, 0.0
        phi0 = x - x_ref
        err = force - (k_fit * phi0 + b)
        if in_contact:
            rs = max(sigma, ep.rls_noise_floor, sqrt(noise_var))
            innov += a_rls * (err - innov)
            since_reset += dt
            level = max(ep.rls_reset_force, ep.rls_change_sigmas * rs * sqrt(a_rls / (2.0 - a_rls)))
            if (abs(innov) > level and since_reset >= ep.rls_refractory
                    and not (p00 >= p0k * 0.999 and p11 >= p0b * 0.999)):
                p00, p01, p10, p11 = p0k, 0.0, 0.0, p0b
                innov, since_reset = 0.0, 0.0
            pp0 = p00 * phi0 + p01
            pp1 = p10 * phi0 + p11
            wound = p00 > (ep.rls_drift_limit * k_fit) ** 2
            lam = 1.0 if (p00 >= p0k * 0.999 or p11 >= p0b * 0.999 or wound) else lam_mem
            den = lam * rs * rs + phi0 * pp0 + pp1
            gk, gb = pp0 / den, pp1 / den
            k_fit = min(max(k_fit + gk * err, k_min), k_max)
            b += gb * err
            a00, a10, a11 = 1.0 - gk * phi0, -gb * phi0, 1.0 - gb  # Joseph form (core.control.force.estimator)
            j00, j01 = a00 * p00 - gk * p10, a00 * p01 - gk * p11
            j10, j11 = a10 * p00 + a11 * p10, a10 * p01 + a11 * p11
            rr = lam * rs * rs
            q01 = (0.5 * (j00 * a10 + j01 * a11 + j10 * a00 - j11 * gk) + rr * gk * gb) / lam
            p00, p01, p10, p11 = (j00 * a00 - j01 * gk + rr * gk * gk) / lam, q01, q01, \
                (j10 * a10 + j11 * a11 + rr * gb * gb) / lam
            post = force - (k_fit * phi0 + b)
            d = post - last_post
            last_post = post
            noise_var += (max(0.5 * d * d, floor2) - noise_var) * nv_a
            if sqrt(max(p00, 0.0)) <= ep.rls_confidence * k_fit:
                k_out = k_fit
                xe_hat = x_ref - b / k_fit
            else:
                xe_hat = x - (k_fit * phi0 + b) / k_out
        kk = k_out
        x_r = f_r / kk + xe_hat
        f_e = f_r - force
        if prev_err is None:
            prev_err = f_e
        err_rate += ((f_e - prev_err) / dt - err_rate) * (dt / (tau_r + dt))
        prev_err = f_e
        scale = min(1.0, op.scheduled.noise_reference / sigma) if sigma > 0.0 else 1.0
        w = op.scheduled.bandwidth * scale
        m_d, b_d = kk / (w * w), 2.0 * op.scheduled.damping_ratio * kk / w
        if command is None:
            command = x
        integrating = in_contact and abs(f_e) < max(op.hold.band, 4.0 * sigma)
        w_int = op.scheduled.integral_bandwidth * scale * scale
        if integrating:
            i_pos += dt * w_int * f_e / kk
        # cyclic compensation (core.control.force.harmonic; ideal sensors: F_r seen as it is)
        cyc = cyclic(t) if ffwd else None
        x_c = i_pos
        if cyc is None or n_harm == 0:
            cyc_key, h_cos, h_sin = None, [0.0] * n_harm, [0.0] * n_harm
        else:
            om, ph, amp = cyc
            if cyc_key != (om, amp):
                cyc_key, h_cos, h_sin = (om, amp), [0.0] * n_harm, [0.0] * n_harm
            g = dt * gamma * f_e if integrating else 0.0
            c0 = c1 = c2 = c3 = 0.0
            for i in range(n_harm):
                hw = (i + 1) * om
                cs, sn = math.cos((i + 1) * ph), math.sin((i + 1) * ph)
                if g:
                    ea, eb = g * cs, g * sn
                    if w_int > 0.0:
                        q = w_int / hw
                        ea, eb = ea - q * eb, eb + q * ea
                    h_cos[i] += ea
                    h_sin[i] += eb
                v = h_cos[i] * cs + h_sin[i] * sn
                d = hw * (h_sin[i] * cs - h_cos[i] * sn)
                c0 += v
                c1 += d
                c2 -= hw * hw * v
                c3 -= hw * hw * d
            x_c = i_pos + c0 / kk
            fr1 += c1
            fr2 += c2
            fr3 += c3
        target = x_r + e + x_c
        if not in_contact and f_r > (c_thr if c_thr > c_sig * sigma else c_sig * sigma):
            target = max(target, command + brake)
        smooth = fr1 / kk + e_dot
        pred = command + smooth * dt
        delta = target - pred
        top = v_load if in_contact else v_app
        v_lim = min(top - min(abs(smooth), top), sqrt(2.0 * a_app * abs(delta)))
        limited = abs(delta) > v_lim * dt
        e_ddot = 0.0
        if in_contact:
            f_model = kk * (x - xe_hat) - force - kk * e
            e_dot = (e_dot + dt * f_model / m_d) / (1.0 + dt * b_d / m_d)
            e += dt * e_dot
            e_ddot = (f_model - b_d * e_dot) / m_d
            target = x_r + e + x_c
            smooth = fr1 / kk + e_dot
            pred = command + smooth * dt
            delta = target - pred
        if limited:
            command = pred + (v_lim * dt if delta > 0 else -v_lim * dt)
            r1, r2, r3 = smooth, 0.0, 0.0
        else:
            command = target
            r1, r2, r3 = smooth, fr2 / kk + e_ddot, fr3 / kk
        # 3. observer
        if obs_first:
            x1, obs_first = x, False
        arg = ob_ps - last_pl if last_u >= 0.0 else ob_ps + last_pl
        flow = last_u * sqrt(arg) if arg > 0.0 else 0.0
        eo = x - x1
        ev = [exp(-(x2 - c) * (x2 - c) * inv_v) for c in v_c]
        ea = [exp(-(x3 - c) * (x3 - c) * inv_a) for c in a_c]
        hb = [p * q for p in ev for q in ea]
        nn = sum([wi * hi for wi, hi in zip(weights, hb, strict=True)])
        drive = nn + ob_gain * flow
        n1 = o11 * x1 + o12 * x2 + o13 * x3 + b1o * drive + l1o * eo
        n2 = o21 * x1 + o22 * x2 + o23 * x3 + b2o * drive + l2o * eo
        n3 = o31 * x1 + o32 * x2 + o33 * x3 + b3o * drive + l3o * eo
        ge, lk = dt * eta * eo, dt * ob_leak * abs(eo)
        weights = [wi + ge * hi - lk * wi for wi, hi in zip(weights, hb, strict=True)]
        x1, x2, x3 = n1, n2, n3
        # 4. inner: command filter + backstepping
        p_l = pa - pb
        if in_first:
            s0, s1, s2, s3, in_first = x, 0.0, 0.0, 0.0, False
        if r1 or r2 or r3:
            u0 = m00 * command + m01 * r1 + m02 * r2 + m03 * r3
            u1 = m10 * command + m11 * r1 + m12 * r2 + m13 * r3
            u2 = m20 * command + m21 * r1 + m22 * r2 + m23 * r3
            u3 = m30 * command + m31 * r1 + m32 * r2 + m33 * r3
        else:
            u0, u1, u2, u3 = m00 * command, m10 * command, m20 * command, m30 * command
        s0, s1, s2, s3 = (f00 * s0 + f01 * s1 + f02 * s2 + f03 * s3 + u0, f10 * s0 + f11 * s1 + f12 * s2 + f13 * s3 + u1,
                          f20 * s0 + f21 * s1 + f22 * s2 + f23 * s3 + u2, f30 * s0 + f31 * s1 + f32 * s2 + f33 * s3 + u3)
        z1 = x - s0
        a1 = s1 - k1 * z1
        z2 = x2 - a1
        a1d = s2 - k1 * (x2 - s1)
        a2 = a1d - k2 * z2
        z3 = x3 - a2
        a1dd = s3 - k1 * (x3 - s2)
        a2d = a1dd - k2 * (x3 - a1d)
        big_u = (beta_1 * s1 + beta_2 * s2 - k3 * z3 - delta_1 + a2d) / p1
        arg = in_ps - p_l if big_u >= 0.0 else in_ps + p_l
        u = big_u / sqrt(arg if arg > in_floor else in_floor)
        if abs(u) > u_lim:
            u = u_lim if u > 0 else -u_lim
        nb = beta_1 + dt * gam1 * (-s1) * z3
        beta_1 = b1lo if nb < b1lo else (b1hi if nb > b1hi else nb)
        nb = beta_2 + dt * gam2 * (-s2) * z3
        beta_2 = b2lo if nb < b2lo else (b2hi if nb > b2hi else nb)
        delta_1 += dt * lam1 * z3
        last_u, last_pl = u, p_l
        # 5. plant: RK4 over [t, t + dt] with u held; the four derivative evaluations are written out on purpose
        # (a call per stage is the cost this loop exists to leave out), as the stages above repeat the core's
        # arithmetic on purpose (test/core/test_reference_loop.py holds them equal)
        uu = u_lim_plant if u > u_lim_plant else (-u_lim_plant if u < -u_lim_plant else u)
        tt = t
        q0 = q_amp * sin(w_d * tt)
        for _ in range(n_sub):
            qm, q1 = q_amp * sin(w_d * (tt + hh)), q_amp * sin(w_d * (tt + h))
            f1 = k_m * (xp - x_e) if xp > x_e else 0.0
            arg = supply - pl if uu >= 0.0 else supply + pl
            ql = vgain * uu * sqrt(arg) if arg > 0.0 else 0.0
            b1, c1 = (area * pl - damping * vp - f1) * inv_m, c_p * (ql + q0 - area * vp - leak * pl)
            v2 = vp + hh * b1
            xs, ps = xp + hh * vp, pl + hh * c1
            f1 = k_m * (xs - x_e) if xs > x_e else 0.0
            arg = supply - ps if uu >= 0.0 else supply + ps
            ql = vgain * uu * sqrt(arg) if arg > 0.0 else 0.0
            b2, c2 = (area * ps - damping * v2 - f1) * inv_m, c_p * (ql + qm - area * v2 - leak * ps)
            v3 = vp + hh * b2
            xs, ps = xp + hh * v2, pl + hh * c2
            f1 = k_m * (xs - x_e) if xs > x_e else 0.0
            arg = supply - ps if uu >= 0.0 else supply + ps
            ql = vgain * uu * sqrt(arg) if arg > 0.0 else 0.0
            b3, c3 = (area * ps - damping * v3 - f1) * inv_m, c_p * (ql + qm - area * v3 - leak * ps)
            v4 = vp + h * b3
            xs, ps = xp + h * v3, pl + h * c3
            f1 = k_m * (xs - x_e) if xs > x_e else 0.0
            arg = supply - ps if uu >= 0.0 else supply + ps
            ql = vgain * uu * sqrt(arg) if arg > 0.0 else 0.0
            b4, c4 = (area * ps - damping * v4 - f1) * inv_m, c_p * (ql + q1 - area * v4 - leak * ps)
            xp += h6 * (vp + 2.0 * (v2 + v3) + v4)
            vp += h6 * (b1 + 2.0 * (b2 + b3) + b4)
            pl += h6 * (c1 + 2.0 * (c2 + c3) + c4)
            tt += h
            q0 = q1
    return forces, time.perf_counter() - t_wall

