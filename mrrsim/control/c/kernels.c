/* mrrsim's control-law kernels in C99: a second implementation, on purpose, of
 * mrrsim/control/kernels.py and mrrsim/fuzzy/kernels.py, line for line, over the same flat
 * workspace (values, layout) and controller floats (tracking, tracking_layout) that the compiled
 * path packs. Every index name (E, THETA, N_RULES, ...) is #defined by the generator from the
 * Python kernels' own constants, so the layout cannot drift; the arithmetic is held to the
 * kernels tick by tick by tests/control/test_export_c.py, for every registered law. */



static real_t sign_of(real_t v) { return (real_t)((v > 0) - (v < 0)); }
static real_t min_of(real_t a, real_t b) { return a < b ? a : b; }
static real_t max_of(real_t a, real_t b) { return a > b ? a : b; }

/* ---- the fuzzy core (fuzzy/kernels.py) --------------------------------------------------- */

static real_t trapezoid(real_t x, real_t inv_rise, real_t rise_offset, real_t inv_fall, real_t fall_offset, real_t height) {
    real_t rise = x * inv_rise + rise_offset;
    real_t fall = fall_offset - x * inv_fall;
    real_t mu = min_of(rise, fall);
    mu = max_of(min_of(mu, 1.0), 0.0);
    return height == 1.0 ? mu : height * mu;
}

static real_t membership(real_t x, int code, const real_t *p) {
    if (code == MF_TRAPEZOID) return trapezoid(x, p[0], p[1], p[2], p[3], p[4]);
    if (code == MF_GAUSSIAN || code == MF_PLATEAU || code == MF_FARTHEST) {
        real_t distance, sigma, height;
        if (code == MF_GAUSSIAN) {
            distance = x - p[0]; sigma = p[1]; height = p[2];
        } else {
            real_t left = p[0], right = p[1];
            sigma = p[2]; height = p[3];
            if (code == MF_PLATEAU) distance = min_of(x - left, 0.0) + max_of(x - right, 0.0);
            else distance = x < 0.5 * (left + right) ? x - right : x - left;
        }
        real_t z = distance / sigma;
        return height * EXP(-0.5 * z * z);
    }
    if (code == MF_BELL) {
        real_t z = FABS((x - p[2]) / p[0]);
        return p[3] / (1.0 + POW(z, 2.0 * p[1]));
    }
    if (code == MF_V_SHAPE) return p[2] * min_of(1.0, FABS(x - p[0]) / p[1]);
    {
        real_t inner = p[0], outer = p[1], corner = p[2], low = p[3], high = p[4];
        real_t shift = p[5], complement = p[6], height = p[7];
        real_t r = FABS(x);
        real_t g = r >= corner ? outer * x + sign_of(x) * (inner - outer) * corner : inner * x;
        real_t ratio = r < 1e-12 ? inner : g / x;
        real_t m = (high - ratio) / (high - low);
        real_t mu = min_of(max_of(min_of(max_of(m, 0.0), 1.0) + shift, 0.0), 1.0);
        return height * (complement == 1 ? 1.0 - mu : mu);
    }
}

static real_t sum_of(const real_t *f, int m) {
    real_t s = 0.0;
    for (int i = 0; i < m; i++) s += f[i];
    return s;
}

static int covered(const real_t *f_lower, int m) { return sum_of(f_lower, m) >= TINY; }

static void weights(int code, const real_t *f_lower, const real_t *f_upper, int m, real_t p, real_t q, real_t *phi) {
    real_t s_lo = sum_of(f_lower, m), s_up = sum_of(f_upper, m);
    for (int i = 0; i < m; i++) {
        if (code == ENGINE_T1) phi[i] = f_lower[i] / s_lo;
        else if (code == ENGINE_TSK1) phi[i] = (f_lower[i] + f_upper[i]) / (s_lo + s_up);
        else if (code == ENGINE_TSK4) phi[i] = (p * f_lower[i] + q * f_upper[i]) / (p * s_lo + q * s_up);
        else phi[i] = (f_lower[i] / s_lo) * p + (f_upper[i] / s_up) * q;
    }
}

static void sorted_by(const real_t *y, int m, int *order) {
    for (int i = 0; i < m; i++) order[i] = i;
    for (int i = 1; i < m; i++) {
        int k = order[i], j = i - 1;
        while (j >= 0 && y[order[j]] > y[k]) { order[j + 1] = order[j]; j--; }
        order[j + 1] = k;
    }
}

static void centroids_of(const real_t *y, const real_t *f_lower, const real_t *f_upper, int m, int first_upper,
                         int *order, real_t *ys, real_t *centroids, int k_max) {
    real_t num_prefix = 0.0, den_prefix = 0.0, acc_num = 0.0, acc_den = 0.0;
    real_t num_suffix[MAX_RULES + 1], den_suffix[MAX_RULES + 1];
    sorted_by(y, m, order);
    num_suffix[m] = den_suffix[m] = 0.0;
    for (int j = m - 1; j >= 0; j--) {
        int i = order[j];
        real_t second = first_upper ? f_lower[i] : f_upper[i];
        acc_num += second * y[i];
        acc_den += second;
        num_suffix[j] = acc_num; den_suffix[j] = acc_den;
    }
    for (int j = 0; j < m; j++) ys[j] = y[order[j]];
    for (int k = 0; k < k_max; k++) {
        int i = order[k];
        real_t first = first_upper ? f_upper[i] : f_lower[i];
        num_prefix += first * y[i];
        den_prefix += first;
        centroids[k] = (num_prefix + num_suffix[k + 1]) / (den_prefix + den_suffix[k + 1]);
    }
}

static real_t exact(const real_t *centroids, int k_max, int maximise) {
    real_t best = centroids[0];
    for (int k = 1; k < k_max; k++)
        if (maximise ? centroids[k] > best : centroids[k] < best) best = centroids[k];
    return best;
}

static real_t ekm(const real_t *ys, int m, const real_t *centroids, int k_max, int maximise) {
    int k = (int)RINT(m / (maximise ? 1.7 : 2.4));
    k = k < 1 ? 1 : (k > k_max ? k_max : k);
    real_t y = centroids[k - 1];
    for (int it = 0; it < m; it++) {
        int below = 0, at_or_below = 0;
        for (int i = 0; i < m; i++) { below += ys[i] < y; at_or_below += ys[i] <= y; }
        int b0 = below < 1 ? 1 : (below > k_max ? k_max : below);
        int b1 = at_or_below < 1 ? 1 : (at_or_below > k_max ? k_max : at_or_below);
        real_t v0 = centroids[b0 - 1], v1 = centroids[b1 - 1];
        int k_new; real_t y_new; int better;
        if (maximise) { if (v1 > v0) { k_new = b1; y_new = v1; } else { k_new = b0; y_new = v0; } better = y_new > y; }
        else { if (v1 < v0) { k_new = b1; y_new = v1; } else { k_new = b0; y_new = v0; } better = y_new < y; }
        if (!better) break;
        k = k_new; y = y_new;
    }
    for (int it = 0; it < m; it++) {
        int moved = 0;
        for (int step = -1; step <= 1; step += 2) {
            int k_new = k + step;
            k_new = k_new < 1 ? 1 : (k_new > k_max ? k_max : k_new);
            real_t y_new = centroids[k_new - 1];
            if (maximise ? y_new > y : y_new < y) { k = k_new; y = y_new; moved = 1; }
        }
        if (!moved) break;
    }
    return y;
}

static real_t eiasc(const real_t *ys, int m, const real_t *centroids, int k_max, int maximise) {
    if (maximise) {
        for (int k = k_max; k > 0; k--)
            if (k == 1 || centroids[k - 1] >= ys[k - 1]) return centroids[k - 1];
    }
    for (int k = 1; k <= k_max; k++)
        if (k == k_max || m == 1 || centroids[k - 1] <= ys[k]) return centroids[k - 1];
    return centroids[k_max - 1];
}

static void interval(int code, const real_t *f_lower, const real_t *f_upper, const real_t *y_left,
                     const real_t *y_right, int m, real_t *out) {
    int k_max = m - 1 > 1 ? m - 1 : 1;
    int order[MAX_RULES];
    real_t ys[MAX_RULES], centroids[MAX_RULES];
    for (int side = 0; side < 2; side++) {
        int maximise = side == 1;
        centroids_of(maximise ? y_right : y_left, f_lower, f_upper, m, !maximise, order, ys, centroids, k_max);
        if (code == ENGINE_KM) out[side] = exact(centroids, k_max, maximise);
        else if (code == ENGINE_EKM) out[side] = ekm(ys, m, centroids, k_max, maximise);
        else out[side] = eiasc(ys, m, centroids, k_max, maximise);
    }
}

static real_t correction(real_t p, real_t q) {
    real_t total = p + q;
    return total > 0 ? p * (q / total) : 0.0;
}

static real_t weighted(const real_t *f, const real_t *y, int m, real_t pivot, real_t sign) {
    real_t total = 0.0;
    for (int i = 0; i < m; i++) total += f[i] * (sign * (y[i] - pivot));
    return total;
}

static void uncertainty_bounds(const real_t *f_lower, const real_t *f_upper, const real_t *y_left,
                               const real_t *y_right, int m, real_t *out) {
    real_t s_lo = sum_of(f_lower, m), s_up = sum_of(f_upper, m);
    real_t yl_0 = weighted(f_lower, y_left, m, 0.0, 1.0) / s_lo, yl_m = weighted(f_upper, y_left, m, 0.0, 1.0) / s_up;
    real_t yr_0 = weighted(f_upper, y_right, m, 0.0, 1.0) / s_up, yr_m = weighted(f_lower, y_right, m, 0.0, 1.0) / s_lo;
    real_t spread = 0.0;
    for (int i = 0; i < m; i++) spread += f_upper[i] - f_lower[i];
    real_t d = spread / s_lo / s_up;
    real_t yl_1 = y_left[0], yl_max = y_left[0], yr_1 = y_right[0], yr_max = y_right[0];
    for (int i = 1; i < m; i++) {
        yl_1 = min_of(yl_1, y_left[i]); yl_max = max_of(yl_max, y_left[i]);
        yr_1 = min_of(yr_1, y_right[i]); yr_max = max_of(yr_max, y_right[i]);
    }
    real_t a = weighted(f_lower, y_left, m, yl_1, 1.0), b = weighted(f_upper, y_left, m, yl_max, -1.0);
    real_t c = weighted(f_upper, y_right, m, yr_1, 1.0), e = weighted(f_lower, y_right, m, yr_max, -1.0);
    real_t yl_upper = min_of(yl_0, yl_m), yr_lower = max_of(yr_0, yr_m);
    out[0] = yl_upper - d * correction(a, b);
    out[1] = yl_upper;
    out[2] = yr_lower;
    out[3] = yr_lower + d * correction(c, e);
}

static real_t reduced(int code, const real_t *f_lower, const real_t *f_upper, const real_t *y_left,
                      const real_t *y_right, int m, real_t *scratch) {
    if (code == ENGINE_WU_MENDEL) {
        uncertainty_bounds(f_lower, f_upper, y_left, y_right, m, scratch);
        return 0.25 * (scratch[0] + scratch[1] + scratch[2] + scratch[3]);
    }
    interval(code, f_lower, f_upper, y_left, y_right, m, scratch);
    return 0.5 * (scratch[0] + scratch[1]);
}

/* ---- the controller's own work (control/kernels.py: track) ---------------------------------- */

static void track(real_t t, const real_t *q, real_t *tracking, const idx *tl, const idx *rows, idx nb) {
    idx j_n = tl[TRACK_JOINTS], k_n = tl[TRACK_COMPONENTS];
    idx ref_at = tl[REF], qd_at = tl[Q_D], qdd_at = tl[QD_D], acc_at = tl[QDD_D];
    if (k_n > 0) {
        idx size = k_n * j_n;
        for (idx j = 0; j < j_n; j++) {
            real_t s = 0.0, c = 0.0, a = 0.0;
            for (idx k = 0; k < k_n; k++) {
                idx at = k * j_n + j;
                real_t arg = tracking[ref_at + size + at] * t + tracking[ref_at + 2 * size + at];
                real_t sin_arg = SIN(arg);
                if (k == 0) {
                    s = tracking[ref_at + at] * sin_arg; c = tracking[ref_at + 3 * size + at] * COS(arg);
                    a = -(tracking[ref_at + 3 * size + at] * tracking[ref_at + size + at]) * sin_arg;
                } else {
                    s += tracking[ref_at + at] * sin_arg; c += tracking[ref_at + 3 * size + at] * COS(arg);
                    a -= (tracking[ref_at + 3 * size + at] * tracking[ref_at + size + at]) * sin_arg;
                }
            }
            tracking[qd_at + j] = tracking[ref_at + 4 * size + j] + s;
            tracking[qdd_at + j] = c;
            tracking[acc_at + j] = a;
        }
    }
    int fresh = tl[TRACK_FRESH] != 0;
    idx state_at = tl[RATE_STATE], rate_at = tl[RATE], e_at = tl[E], ed_at = tl[E_DOT], est_at = tl[QD_EST];
    idx q_at = tl[Q], qddr_at = tl[QD_D_ROWS], accr_at = tl[QDD_D_ROWS];
    for (idx r = 0; r < nb; r++) {
        idx g = rows[r];
        for (idx j = 0; j < j_n; j++) {
            idx at = g * j_n + j;
            real_t qm = q[at];
            idx s0 = state_at + 3 * at;
            if (fresh) {
                for (int i = 0; i < 3; i++)
                    tracking[s0 + i] = tracking[RATE_SQ + i] * qm + tracking[RATE_SV + i] * tracking[rate_at + at];
            } else {
                real_t x0 = tracking[s0], x1 = tracking[s0 + 1], x2 = tracking[s0 + 2];
                tracking[rate_at + at] = tracking[RATE_C] * x0 + tracking[RATE_C + 1] * x1 + tracking[RATE_C + 2] * x2
                                         + tracking[RATE_D] * qm;
                for (int i = 0; i < 3; i++)
                    tracking[s0 + i] = (tracking[RATE_A + 3 * i] * x0 + tracking[RATE_A + 3 * i + 1] * x1
                                        + tracking[RATE_A + 3 * i + 2] * x2) + tracking[RATE_B + i] * qm;
            }
            tracking[est_at + at] = tracking[rate_at + at];
            tracking[e_at + at] = tracking[qd_at + j] - qm;
            tracking[ed_at + at] = tracking[qdd_at + j] - tracking[rate_at + at];
            tracking[q_at + at] = qm;
            tracking[qddr_at + at] = tracking[qdd_at + j];
            tracking[accr_at + at] = tracking[acc_at + j];
        }
    }
}

/* ---- PD (control/kernels.py: pd_tick) ------------------------------------------------------- */

static int pd_tick(real_t t, const real_t *q, real_t *tracking, const idx *tl, real_t *values, const idx *layout) {
    idx nb = layout[PD_ROWS], j_n = layout[PD_JOINTS];
    const idx *rows = layout + PD_HEAD + PD_SEGMENTS;
    track(t, q, tracking, tl, rows, nb);
    idx e_at = tl[E], ed_at = tl[E_DOT], tau_at = tl[TAU];
    for (idx r = 0; r < nb; r++) {
        idx g = rows[r];
        for (idx j = 0; j < j_n; j++) {
            idx at = g * j_n + j, own = r * j_n + j;
            real_t u = values[layout[PD_KP] + own] * tracking[e_at + at] + values[layout[PD_KD] + own] * tracking[ed_at + at];
            values[layout[PD_U] + own] = u;
            tracking[tau_at + at] = u;
        }
    }
    return 0;
}

/* ---- the joint-space baselines (control/kernels.py: joint_tick) --------------------------------- */

static real_t friction_of(idx r, idx g, idx j, const real_t *tracking, const idx *tl, const real_t *values,
                          const idx *layout) {
    if (layout[JL_FRICTION] == 0) return 0.0;
    idx j_n = layout[JL_JOINTS], at = g * j_n + j;
    real_t v = tracking[tl[layout[JL_FRICTION_ESTIMATE] != 0 ? QD_EST : QD_D_ROWS] + at];
    real_t coulomb = tracking[tl[FRICTION] + 2 * at], viscous = tracking[tl[FRICTION] + 2 * at + 1];
    return coulomb * TANH(v / values[layout[JL_SMOOTHING] + r * j_n + j]) + viscous * v;
}

static real_t mass_times(idx g, idx j, idx j_n, const real_t *tracking, const idx *tl, const real_t *vector) {
    idx base = tl[MASS] + (g * j_n + j) * j_n;
    real_t total = 0.0;
    for (idx k = 0; k < j_n; k++) total += tracking[base + k] * vector[k];
    return total;
}

static int joint_tick(real_t t, const real_t *q, real_t *tracking, const idx *tl, real_t *values, const idx *layout) {
    idx nb = layout[JL_ROWS], j_n = layout[JL_JOINTS], kind = layout[JL_KIND];
    const idx *rows = layout + JL_HEAD + JL_SEGMENTS;
    track(t, q, tracking, tl, rows, nb);
    idx e_at = tl[E], ed_at = tl[E_DOT], tau_at = tl[TAU], acc_at = tl[QDD_D_ROWS], scratch = layout[JL_SCRATCH];
    int inertial = layout[JL_INERTIAL] != 0;
    real_t dt = tracking[PERIOD];
    for (idx r = 0; r < nb; r++) {
        idx g = rows[r];
        for (idx j = 0; j < j_n; j++) {
            idx at = g * j_n + j, own = r * j_n + j;
            real_t e = tracking[e_at + at], e_dot = tracking[ed_at + at];
            real_t u_pd = values[layout[JL_KP] + own] * e + values[layout[JL_KD] + own] * e_dot;
            real_t u_i = 0.0, u_s = 0.0, s = 0.0;
            if (kind == KIND_PID) {
                real_t bound = values[layout[JL_I_LIMIT] + own] / values[layout[JL_KI] + own];
                real_t integral = max_of(min_of(values[layout[JL_INTEGRAL] + own] + e * dt, bound), -bound);
                values[layout[JL_INTEGRAL] + own] = integral;
                u_i = values[layout[JL_KI] + own] * integral;
            }
            if (kind == KIND_SLIDING_MODE) {
                s = e_dot + values[layout[JL_SLOPE] + own] * e;
                u_s = values[layout[JL_SWITCHING] + own] * max_of(min_of(s / values[layout[JL_LAYER] + own], 1.0), -1.0);
            }
            real_t u_model = friction_of(r, g, j, tracking, tl, values, layout);
            if (layout[JL_GRAVITY] != 0) u_model += tracking[tl[GRAVITY] + at];
            if (kind == KIND_COMPUTED_TORQUE) {
                values[scratch + j] = u_pd; values[scratch + j_n + j] = tracking[acc_at + at];
            } else if (inertial) {
                values[scratch + j] = u_s;
                values[scratch + j_n + j] = tracking[acc_at + at] + values[layout[JL_SLOPE] + own] * e_dot;
            }
            values[layout[JL_U_PD] + own] = u_pd; values[layout[JL_U_I] + own] = u_i;
            values[layout[JL_U_S] + own] = u_s; values[layout[JL_U_MODEL] + own] = u_model; values[layout[JL_S] + own] = s;
        }
        if (inertial) {
            for (idx j = 0; j < j_n; j++) {
                idx own = r * j_n + j;
                real_t feedforward = mass_times(g, j, j_n, tracking, tl, values + scratch + j_n);
                real_t through = mass_times(g, j, j_n, tracking, tl, values + scratch);
                values[layout[JL_U_MODEL] + own] += feedforward + tracking[tl[BIAS] + g * j_n + j];
                if (kind == KIND_COMPUTED_TORQUE) values[layout[JL_U_PD] + own] = through;
                else values[layout[JL_U_S] + own] = through;
            }
        }
        for (idx j = 0; j < j_n; j++) {
            idx own = r * j_n + j;
            tracking[tau_at + g * j_n + j] = (values[layout[JL_U_PD] + own] + values[layout[JL_U_I] + own])
                                             + (values[layout[JL_U_S] + own] + values[layout[JL_U_MODEL] + own]);
        }
    }
    return 0;
}

/* ---- the fuzzy-PD laws (control/kernels.py: fuzzy_linear_tick, fuzzy_reduced_tick) ------------ */

static real_t dead_zoned(real_t r, real_t width) { return sign_of(r) * max_of(FABS(r) - width, 0.0); }

static int fire(idx b, idx g, idx j, real_t *tracking, const idx *tl, real_t *values, const idx *layout,
                const idx *atom_input, const idx *rule_atoms, real_t *mu, real_t *f_lower, real_t *f_upper) {
    idx j_n = layout[N_JOINTS], m_n = layout[N_RULES], n_atoms = layout[N_ATOMS];
    idx at = g * j_n + j, own = b * j_n + j;
    real_t e = tracking[tl[E] + at], e_dot = tracking[tl[E_DOT] + at];
    values[layout[U_PD] + own] = values[layout[KP] + own] * e + values[layout[KD] + own] * e_dot;
    real_t x0 = max_of(min_of(e / values[layout[E_SCALE] + own], 1.0), -1.0);
    real_t x1 = max_of(min_of(e_dot / values[layout[E_DOT_SCALE] + own], 1.0), -1.0);
    values[layout[E_N] + own] = x0;
    values[layout[E_DOT_N] + own] = x1;
    for (idx a = 0; a < n_atoms; a++) {
        idx p = layout[ATOMS] + (b * n_atoms + a) * ATOM_WIDTH;
        real_t x = atom_input[a] == 0 ? x0 : x1;
        mu[a] = membership(x, (int)values[p], values + p + 1);
    }
    int minimum = layout[MINIMUM_TNORM] != 0;
    for (idx i = 0; i < m_n; i++) {
        real_t lo = mu[rule_atoms[i]], up = mu[rule_atoms[m_n + i]];
        real_t lo2 = mu[rule_atoms[2 * m_n + i]], up2 = mu[rule_atoms[3 * m_n + i]];
        f_lower[i] = minimum ? min_of(lo, lo2) : lo * lo2;
        f_upper[i] = minimum ? min_of(up, up2) : up * up2;
        values[layout[F_LOWER] + own * m_n + i] = f_lower[i];
        values[layout[F_UPPER] + own * m_n + i] = f_upper[i];
    }
    return covered(f_lower, (int)m_n);
}

static void times_f_inv(const real_t *v, idx f_inv, idx b, idx two_m, int diagonal, const real_t *values, real_t *out) {
    if (diagonal) {
        for (idx k = 0; k < two_m; k++) out[k] = v[k] * values[f_inv + b * two_m + k];
        return;
    }
    idx base = f_inv + b * two_m * two_m;
    for (idx k = 0; k < two_m; k++) {
        real_t total = 0.0;
        for (idx i = 0; i < two_m; i++) total += v[i] * values[base + i * two_m + k];
        out[k] = total;
    }
}

static void adapt(idx b, idx j_n, idx two_m, const real_t *x_big, const real_t *r, real_t *seen, real_t *xtr,
                  real_t *drift, real_t *out, real_t *leaked, real_t dt, real_t *values, const idx *layout) {
    int robust = layout[ROBUST] != 0, folded = layout[FOLDED] != 0;
    for (idx j = 0; j < j_n; j++) {
        seen[j] = robust ? dead_zoned(r[j], values[layout[DEAD_ZONE] + b * j_n + j]) : r[j];
        for (idx k = 0; k < two_m; k++) xtr[j * two_m + k] = x_big[j * two_m + k] * seen[j];
    }
    int shared = layout[ANY_SHARED] != 0 && values[layout[SHARED] + b] != 0.0;
    if (shared) {
        for (idx k = 0; k < two_m; k++) {
            real_t total = 0.0;
            for (idx j = 0; j < j_n; j++) total += xtr[j * two_m + k];
            for (idx j = 0; j < j_n; j++) xtr[j * two_m + k] = total;
        }
    }
    idx theta = layout[THETA] + b * j_n * two_m, theta0 = layout[THETA0] + b * two_m, f_inv = layout[F_INV];
    real_t gradient = values[layout[GRADIENT] + b];
    int diagonal = layout[DIAGONAL_F] != 0;
    if (folded) {
        for (idx j = 0; j < j_n; j++)
            for (idx k = 0; k < two_m; k++) {
                idx at = theta + j * two_m + k;
                values[at] = values[at] + xtr[j * two_m + k] * (gradient * (dt * values[f_inv + b * two_m + k]));
            }
        return;
    }
    real_t leak = values[layout[SIGMA] + b], nu = values[layout[NU] + b], size_total = 0.0;
    for (idx j = 0; j < j_n; j++) size_total += FABS(r[j]);
    int algebraic = layout[ANY_ALGEBRAIC] != 0 && values[layout[ALGEBRAIC] + b] != 0.0;
    real_t radius = values[layout[RADIUS] + b];
    for (idx j = 0; j < j_n; j++) {
        times_f_inv(xtr + j * two_m, f_inv, b, two_m, diagonal, values, out);
        if (layout[LEAKS] != 0) {
            real_t size = shared ? size_total : FABS(r[j]);
            for (idx k = 0; k < two_m; k++)
                drift[k] = (leak + nu * size) * (values[theta + j * two_m + k] - values[theta0 + k]);
            times_f_inv(drift, f_inv, b, two_m, diagonal, values, leaked);
            for (idx k = 0; k < two_m; k++) out[k] = out[k] - leaked[k];
        }
        if (algebraic) {
            for (idx k = 0; k < two_m; k++) values[theta + j * two_m + k] = out[k];
            continue;
        }
        real_t norm = 0.0;
        for (idx k = 0; k < two_m; k++) {
            real_t moved = values[theta + j * two_m + k] + gradient * (dt * out[k]);
            drift[k] = moved - values[theta0 + k];
            out[k] = moved;
            norm += drift[k] * drift[k];
        }
        norm = SQRT(norm);
        int outside = layout[PROJECTS] != 0 && norm > radius;
        for (idx k = 0; k < two_m; k++)
            values[theta + j * two_m + k] = outside ? values[theta0 + k] + drift[k] * (radius / norm) : out[k];
    }
}

static void compensate(idx b, idx g, idx j_n, real_t dt, const real_t *tracking, const idx *tl, real_t *values,
                       const idx *layout) {
    idx p_n = layout[N_FEATURES], c_n = layout[N_CENTRES], pairs = layout[N_PAIRS];
    idx e_at = tl[E], ed_at = tl[E_DOT], q_at = tl[Q], qd_at = tl[QD_EST], qdd_at = tl[QD_D_ROWS];
    real_t w[MAX_JOINTS], r[MAX_JOINTS], seen[MAX_JOINTS], s[MAX_PAIRS], psi[MAX_FEATURES];
    real_t norm_r = 0.0;
    for (idx j = 0; j < j_n; j++) {
        idx at = g * j_n + j, own = b * j_n + j;
        real_t lam = values[layout[C_LAMBDA] + own];
        w[j] = tracking[qdd_at + at] + lam * tracking[e_at + at];
        r[j] = tracking[ed_at + at] + lam * tracking[e_at + at];
        seen[j] = layout[C_DEAD_ZONE] != 0 ? dead_zoned(r[j], values[layout[C_DEAD_ZONE_WIDTH] + own]) : r[j];
        norm_r += r[j] * r[j];
    }
    norm_r = SQRT(norm_r);
    idx p = 0;
    for (idx i = 0; i < j_n; i++)
        for (idx j = i; j < j_n; j++) {
            real_t qd_i = tracking[qd_at + g * j_n + i], qd_j = tracking[qd_at + g * j_n + j];
            s[p] = qd_i * w[j] + (i != j ? qd_j * w[i] : 0.0);
            p++;
        }
    real_t width = values[layout[C_WIDTH] + b];
    real_t gain_dt = dt * values[layout[C_GAIN] + b];
    real_t leak = values[layout[C_SIGMA] + b] + values[layout[C_NU] + b] * norm_r;
    idx weights_at = layout[WEIGHTS] + b * p_n * j_n;
    real_t frobenius = 0.0;
    for (idx c = 0; c < c_n; c++) {
        real_t distance = 0.0;
        for (idx k = 1; k < j_n; k++)
            distance += 1.0 - COS(tracking[q_at + g * j_n + k] - values[layout[CENTRES] + c * (j_n - 1) + k - 1]);
        real_t phi = EXP(-distance / (width * width));
        for (idx k = 0; k < pairs; k++) psi[c * pairs + k] = phi * s[k];
    }
    for (idx k = 0; k < p_n; k++)
        for (idx j = 0; j < j_n; j++) {
            idx at = weights_at + k * j_n + j;
            real_t step = psi[k] * seen[j];
            if (layout[C_LEAKS] != 0) step -= leak * values[at];
            values[at] = values[at] + gain_dt * step;
            frobenius += values[at] * values[at];
        }
    frobenius = SQRT(frobenius);
    real_t radius = values[layout[C_RADIUS] + b];
    real_t scale = layout[C_PROJECTS] != 0 && frobenius > radius ? radius / frobenius : 1.0;
    for (idx j = 0; j < j_n; j++) {
        real_t u = 0.0;
        for (idx k = 0; k < p_n; k++) {
            idx at = weights_at + k * j_n + j;
            if (scale != 1.0) values[at] = values[at] * scale;
            u += psi[k] * values[at];
        }
        values[layout[U_E] + b * j_n + j] = u;
    }
}

static void finish(idx b, idx g, real_t *tracking, const idx *tl, real_t *values, const idx *layout) {
    idx j_n = layout[N_JOINTS], tau_at = tl[TAU];
    for (idx j = 0; j < j_n; j++)
        tracking[tau_at + g * j_n + j] = values[layout[U_PD] + b * j_n + j] + values[layout[U_FUZZY] + b * j_n + j];
    if (layout[COMPENSATED] != 0) {
        compensate(b, g, j_n, tracking[PERIOD], tracking, tl, values, layout);
        for (idx j = 0; j < j_n; j++) tracking[tau_at + g * j_n + j] += values[layout[U_E] + b * j_n + j];
    }
}

static int fuzzy_tick(real_t t, const real_t *q, real_t *tracking, const idx *tl, real_t *values, const idx *layout,
                      int linear) {
    idx nb = layout[N_ROWS], j_n = layout[N_JOINTS], m_n = layout[N_RULES], n_atoms = layout[N_ATOMS];
    const idx *atom_input = layout + TABLES, *rule_atoms = layout + TABLES + n_atoms;
    const idx *rows = layout + TABLES + n_atoms + 4 * m_n;
    idx two_m = 2 * m_n;
    real_t mu[MAX_ATOMS], f_lower[MAX_RULES], f_upper[MAX_RULES], phi[MAX_RULES], y_left[MAX_RULES], four[4];
    real_t x_big[MAX_JOINTS * 2 * MAX_RULES], xtr[MAX_JOINTS * 2 * MAX_RULES], r_row[MAX_JOINTS], seen[MAX_JOINTS];
    real_t drift[2 * MAX_RULES], out[2 * MAX_RULES], leaked[2 * MAX_RULES];
    track(t, q, tracking, tl, rows, nb);
    for (idx b = 0; b < nb; b++) {
        idx g = rows[b];
        for (idx j = 0; j < j_n; j++) {
            if (!fire(b, g, j, tracking, tl, values, layout, atom_input, rule_atoms, mu, f_lower, f_upper))
                return (int)(1 + g * j_n + j);
            real_t x0 = values[layout[E_N] + b * j_n + j], x1 = values[layout[E_DOT_N] + b * j_n + j];
            if (linear) {
                weights((int)layout[ENGINE], f_lower, f_upper, (int)m_n, values[layout[ENGINE_P] + b],
                        values[layout[ENGINE_P_PRIME] + b], phi);
                for (idx i = 0; i < m_n; i++) {
                    x_big[j * two_m + i] = x0 * phi[i];
                    x_big[j * two_m + m_n + i] = x1 * phi[i];
                }
                r_row[j] = x1 + values[layout[LAMBDA] + b * j_n + j] * x0;
            } else {
                for (idx i = 0; i < m_n; i++)
                    y_left[i] = x0 * values[layout[A1] + b * m_n + i] + x1 * values[layout[A2] + b * m_n + i];
                real_t y = reduced((int)layout[ENGINE], f_lower, f_upper, y_left, y_left, (int)m_n, four);
                values[layout[U_FUZZY] + b * j_n + j] = values[layout[GAIN] + b * j_n + j] * y;
            }
        }
        if (linear) {
            if (layout[ADAPTS] != 0) {
                for (idx j = 0; j < j_n; j++) values[layout[R] + b * j_n + j] = r_row[j];
                adapt(b, j_n, two_m, x_big, r_row, seen, xtr, drift, out, leaked, tracking[PERIOD], values, layout);
            }
            idx theta = layout[THETA] + b * j_n * two_m;
            for (idx j = 0; j < j_n; j++) {
                real_t y = 0.0;
                for (idx k = 0; k < two_m; k++) y += x_big[j * two_m + k] * values[theta + j * two_m + k];
                values[layout[U_FUZZY] + b * j_n + j] = values[layout[GAIN] + b * j_n + j] * y;
            }
        }
        finish(b, g, tracking, tl, values, layout);
    }

    return 0;
}
