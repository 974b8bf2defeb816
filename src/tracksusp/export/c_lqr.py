"""C99 source of the LQR with preview (:class:`tracksusp.active.lqr.LQR`) at one speed.

Per step, as :meth:`LQR.force`::

    u = −K x − K_ξ ξ,   force = clip(u, −u_max, u_max)

with ``K`` the discrete LQR gain and ``K_ξ`` the preview feed-forward gain at the exported
speed (:meth:`LQR.road_model`).
"""

from __future__ import annotations

from tracksusp.active.lqr import LQR
from tracksusp.errors import DesignError, check_positive
from tracksusp.export.api import Interface, header_text, interface, interface_source
from tracksusp.export.emit import c_array

__all__ = ["lqr_sources"]

_STEP = r"""
int ctrl_init(ctrl_t *c)
{
    c->steps = 0;
    c->saturated = 0;
    c->limit_hits = 0;
    c->status = CTRL_OK;
    c->iterations = 0;
    c->n_active = 0;
    c->n_general = 0;
    c->max_iter = 0;
    return CTRL_OK;
}

int ctrl_step(ctrl_t *c, const double *x, const double *preview, double *force)
{
    int i, j, sat = 0;
    c->steps++;
    for (j = 0; j < CTRL_NX; ++j) {
        if (x[j] != x[j]) goto bad;
    }
    for (j = 0; j < CTRL_NXI; ++j) {
        if (preview[j] != preview[j]) goto bad;
    }
    for (i = 0; i < CTRL_NU; ++i) {
        double a = 0.0, b = 0.0, u;
        for (j = 0; j < CTRL_NX; ++j) a += K[i][j] * x[j];
        for (j = 0; j < CTRL_NXI; ++j) b += KXI[i][j] * preview[j];
        u = -a - b;
        if (u > CTRL_FORCE_LIMIT) { u = CTRL_FORCE_LIMIT; sat = 1; }
        else if (u < -CTRL_FORCE_LIMIT) { u = -CTRL_FORCE_LIMIT; sat = 1; }
        else if (u == CTRL_FORCE_LIMIT || u == -CTRL_FORCE_LIMIT) sat = 1;
        force[i] = u;
    }
    c->saturated += sat;
    c->status = CTRL_OK;
    return CTRL_OK;
bad:
    for (i = 0; i < CTRL_NU; ++i) force[i] = 0.0;
    c->status = CTRL_BAD_INPUT;
    return CTRL_BAD_INPUT;
}
"""


def lqr_sources(lqr: LQR, speed: float) -> tuple[str, str, Interface]:
    """``(controller.h, controller.c, interface)`` of ``lqr`` at ``speed`` (m/s).

    Parameters
    ----------
    lqr : LQR
    speed : float
        Vehicle speed the preview model is built for (m/s).
    """
    if not isinstance(lqr, LQR):
        raise DesignError("controller", type(lqr).__name__, "an LQR")
    speed = check_positive("speed", speed, "m/s")
    rp, K_xi = lqr.road_model(speed)
    itf = interface("lqr", lqr, rp)
    header = header_text(
        itf,
        "Sampled LQR with road preview: force = clip(-K x - K_xi preview, +-CTRL_FORCE_LIMIT).",
        "",
    )
    source = (
        '#include "controller.h"\n\n'
        + "/* feedback gain K (N per unit state), row i = actuator input i */\n"
        + c_array("K", lqr.K, "LQR gain K")
        + "/* preview feed-forward gain K_xi (N/m) at CTRL_SPEED */\n"
        + c_array("KXI", K_xi, "preview gain K_xi")
        + interface_source(itf)
        + _STEP
    )
    return header, source, itf
