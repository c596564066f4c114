r"""``relcourse scenes``: the preset scenes, one line each (name, the paper's figure, title).

Examples
--------
>>> from relcourse.cli import main
>>> main(["scenes"])                                      # doctest: +ELLIPSIS
camera_concluding ...
fig02_point ...
0
"""

__all__ = ["add_parser", "run"]


def add_parser(sub):
    """Register ``relcourse scenes`` on the subparsers ``sub``."""
    scenes = sub.add_parser(
        "scenes", help="list the preset scenes, one line each",
        description="List the presets of relcourse.scenes: name, the paper's figure, title.",
    )
    scenes.set_defaults(func=run)
    return scenes


def run(args):
    """Run ``relcourse scenes``."""
    from relcourse import scenes

    rows = scenes.summary()
    width = max(len(name) for name, _, _ in rows)
    for name, figure, title in rows:
        print(f"{name:<{width}}  {figure:<18}  {title}")
    return 0
