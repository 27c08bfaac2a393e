"""``walktune plot-fit P.json CLIP.bvh -o fig.png``: Fig. 2 of the paper for a tuned parameter set.

Plots the left hip flexion angle over one gait cycle for the MoCap, the procedure with the default
parameters (before tuning) and the procedure with the file's parameters (after tuning). The angle is
the thigh's (hip to knee) inclination from the vertical in the walking frame's sagittal plane,
forward positive, measured the same way on both sides from joint positions.
"""

import math
import os

from .common import CliError, add_clip_options
from .cmd_eval import evaluate
from .cmd_tune import DEFAULT_FRAMES_PER_CYCLE


def register(subparsers):
    parser = subparsers.add_parser(
        "plot-fit",
        prog="walktune plot-fit",
        help="plot the left hip angle over a cycle: MoCap vs procedure before and after tuning",
        description="Plot the left hip flexion angle over a gait cycle for the MoCap, the default "
                    "parameters and a tuned parameter set (the paper's Fig. 2).",
    )
    parser.add_argument("params", metavar="P.json", help="tuned parameter-set file (walktune.params)")
    parser.add_argument("clip", metavar="CLIP.bvh", help="BVH clip the set was tuned on")
    parser.add_argument("-o", "--output", required=True, metavar="FIG.png", help="image to write (PNG, SVG, PDF)")
    parser.add_argument("--cycle", type=int, default=None, metavar="K",
                        help="gait cycle (default: the file's own cycle, else the steadiest one)")
    parser.add_argument("--frames-per-cycle", type=int, default=DEFAULT_FRAMES_PER_CYCLE, metavar="K")
    parser.add_argument("--preset", default="auto", help="joint-name preset for the role mapping (default auto)")
    parser.add_argument("--dpi", type=int, default=120)
    add_clip_options(parser)
    parser.set_defaults(func=run, json=False)
    return parser


def hip_flexion_deg(positions, hip, knee):
    """Thigh inclination from the vertical in the sagittal (Y, Z) plane, forward (+Y) positive."""
    import numpy as np

    v = positions[:, knee, :] - positions[:, hip, :]
    return np.degrees(np.arctan2(v[:, 1], -v[:, 2]))


def run(args):
    ext = os.path.splitext(args.output)[1].lower()
    if ext not in (".png", ".svg", ".pdf"):
        raise CliError("-o: %s must end in .png, .svg or .pdf" % args.output)
    out_dir = os.path.dirname(os.path.abspath(args.output))
    if not os.path.isdir(out_dir):
        raise CliError("-o: folder %s does not exist" % out_dir)
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        raise CliError("plot-fit needs matplotlib (apt install python3-matplotlib)") from None
    import numpy as np

    from ..native import _native
    from .cmd_tune import prepare_fit

    out, objective, x, defaults = evaluate(args)
    _, fit = prepare_fit(args)
    limbs = fit.limb_joints
    hip, knee = limbs["L"]["hip"], limbs["L"]["knee"]
    if hip < 0 or knee < 0:
        raise CliError("%s: the left hip or knee is not mapped to a joint" % args.clip)
    k = objective.frames_per_cycle
    phase = 100.0 * np.arange(k + 1) / k

    def closed(a):
        return np.append(a, a[0])  # The cycle is periodic: draw the last frame back to phase 100 %.

    mocap = hip_flexion_deg(objective.target_positions, hip, knee)
    objective(defaults)
    before = hip_flexion_deg(objective.procedure_positions(), hip, knee)
    objective(x)
    after = hip_flexion_deg(objective.procedure_positions(), hip, knee)

    fig, ax = plt.subplots(figsize=(7.0, 4.0))
    ax.plot(phase, closed(mocap), color="black", linewidth=2.2, label="MoCap")
    ax.plot(phase, closed(before), color="tab:orange", linestyle="--", label="procedure, defaults (before)")
    ax.plot(phase, closed(after), color="tab:blue", label="procedure, tuned (after)")
    info = out["cycle"]
    ax.set_title("Left hip flexion over a gait cycle: %s, cycle %d\nMPJPE %.1f cm before, %.1f cm after"
                 % (os.path.basename(args.clip), info["cycle"], 100 * out["defaults"]["mpjpe_m"],
                    100 * out["fit"]["mpjpe_m"]), fontsize=10)
    ax.set_xlabel("gait cycle (%, 0 = left heel strike)")
    ax.set_ylabel("thigh from vertical, forward + (deg)")
    ax.set_xlim(0, 100)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    fig.tight_layout()
    fig.savefig(args.output, dpi=args.dpi)
    plt.close(fig)
    print("wrote %s (left hip flexion: MoCap range %.1f..%.1f deg, RMS error %.1f deg before, %.1f deg after)"
          % (args.output, mocap.min(), mocap.max(), math.sqrt(float(np.mean((before - mocap) ** 2))),
             math.sqrt(float(np.mean((after - mocap) ** 2)))))
    return 0
