"""Independent float64 references of the samples/brdf/ models, written by hand from the published formulas
(angles and azimuths for Oren-Nayar, not the shaders' vector algebra). Used by tests/test_bench*.py and
tests/test_stress*.py; not a test module itself."""
import numpy as np


def _unit(v):
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def angles(normal, light, view):
    """Zenith angles theta_i, theta_r and cos(phi_i - phi_r) from a tangent frame of the normal."""
    n, light, v = _unit(normal), _unit(light), _unit(view)
    helper = np.where(np.abs(n[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
    t1 = _unit(np.cross(n, helper))
    t2 = np.cross(n, t1)
    cos_i = np.clip(np.sum(n * light, axis=1), -1, 1)
    cos_r = np.clip(np.sum(n * v, axis=1), -1, 1)
    phi_i = np.arctan2(np.sum(light * t2, axis=1), np.sum(light * t1, axis=1))
    phi_r = np.arctan2(np.sum(v * t2, axis=1), np.sum(v * t1, axis=1))
    return np.arccos(cos_i), np.arccos(cos_r), np.cos(phi_i - phi_r)


def qualitative_on(normal, light, view, roughness):
    """Oren & Nayar 1994 qualitative model: cos(theta_i) (A + B max(0, cos dphi) sin(alpha) tan(beta))."""
    ti, tr, cos_dphi = angles(normal, light, view)
    s2 = roughness * roughness
    a = 1 - 0.5 * s2 / (s2 + 0.33)
    b = 0.45 * s2 / (s2 + 0.09)
    alpha, beta = np.maximum(ti, tr), np.minimum(ti, tr)
    return np.maximum(np.cos(ti), 0) * (a + b * np.maximum(0, cos_dphi) * np.sin(alpha) * np.tan(beta))


def fujii_on(normal, light, view, roughness):
    """Fujii's improved model: cos(theta_i) (A + B s / t), s = cos dphi sin ti sin tr, t = max(cos) if s > 0 else 1."""
    ti, tr, cos_dphi = angles(normal, light, view)
    s = cos_dphi * np.sin(ti) * np.sin(tr)
    t = np.where(s > 0, np.maximum(np.cos(ti), np.cos(tr)), 1.0)
    a = 1 / (1 + (np.pi / 2 - 2 / 3) * roughness)
    return np.maximum(np.cos(ti), 0) * (a + roughness * a * s / t)


def _fon_albedo_exact(mu, r):
    a = 1 / (1 + (0.5 - 2 / (3 * np.pi)) * r)
    si = np.sqrt(1 - mu * mu)
    g = si * (np.arccos(mu) - si * mu) + (2 / 3) * ((si / mu) * (1 - si ** 3) - si)
    return a + r * a / np.pi * g


def eon(normal, light, view, roughness, albedo):
    """EON (Portsmouth et al. 2025) with the exact FON albedo, times pi cos(theta_i); per colour channel."""
    ti, tr, cos_dphi = angles(normal, light, view)
    mu_i, mu_o = np.cos(ti), np.cos(tr)
    s = cos_dphi * np.sin(ti) * np.sin(tr)
    s_over_t = np.where(s > 0, s / np.maximum(mu_i, mu_o), s)
    r = roughness
    a = 1 / (1 + (0.5 - 2 / (3 * np.pi)) * r)
    rho = np.asarray(albedo, dtype=np.float64)[None, :]
    f_ss = rho * (a * (1 + r * s_over_t))[:, None]
    e_avg = a * (1 + (2 / 3 - 28 / (15 * np.pi)) * r)
    rho_ms = rho * rho * e_avg / (1 - rho * (1 - e_avg))
    f_ms = rho_ms * (np.maximum(1e-7, 1 - _fon_albedo_exact(mu_o, r))
                     * np.maximum(1e-7, 1 - _fon_albedo_exact(mu_i, r)) / max(1e-7, 1 - e_avg))[:, None]
    return mu_i[:, None] * (f_ss + f_ms)


def lambert(normal, light):
    return np.maximum(0, np.sum(_unit(normal) * _unit(light), axis=1))
