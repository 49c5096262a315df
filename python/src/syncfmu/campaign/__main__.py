"""`python -m syncfmu.campaign run FILE | report DATASET | reproduce` (docs/campaign.md); the console
script `syncfmu-campaign` is the same."""

import argparse
import pathlib
import sys

from . import run as running
from . import spec

BUILTIN = spec.EXAMPLES / "small.toml"


def main(argv: list[str] | None = None) -> int:
    """The command line; returns the exit status (0, 1 for a bad campaign file or dataset, 130 when
    interrupted)."""
    parser = argparse.ArgumentParser(prog="python -m syncfmu.campaign", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    r = commands.add_parser("run", help="run a campaign file's cases into a Parquet dataset (resumes)")
    r.add_argument("file", help="the campaign file (TOML), or a built-in campaign: small, roa, policies")
    r.add_argument("--out", type=pathlib.Path, help="the dataset folder (default: out/campaigns/<name>)")
    execution = r.add_argument_group("where the batches run")
    execution.add_argument("--scheduler", help="address of an existing Dask scheduler, tcp://HOST:PORT "
                           "(default: a LocalCluster with one worker per core)")
    execution.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    execution.add_argument("--fmus", type=pathlib.Path, default=running.DEFAULT_FMUS,
                           help=f"the packaged FMUs, sent to the workers (default: {running.DEFAULT_FMUS})")
    execution.add_argument("--fmus-on-workers", help="a folder of the FMUs that every worker reads itself "
                           "(a shared path); nothing is sent")
    execution.add_argument("--syncfmu", default=str(running.DEFAULT_SYNCFMU),
                           help="the syncfmu binary, a path valid on every worker "
                           f"(default: {running.DEFAULT_SYNCFMU})")
    r.add_argument("--engine", choices=spec.ENGINES, help="the master that runs the cases: rust (syncfmu batch) "
                   "or fmpy (syncfmu.cosim in the worker); default: the campaign file's engine, else rust")
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    p = commands.add_parser("report", help="write an HTML report (and PNGs) of a dataset")
    p.add_argument("dataset", type=pathlib.Path)
    p.add_argument("--out", type=pathlib.Path, help="the report's folder (default: DATASET-report, beside the dataset)")
    q = commands.add_parser("reproduce", help="run the small built-in campaign and report it")
    q.add_argument("--out", type=pathlib.Path, default=pathlib.Path("out/campaign"),
                   help="folder of its dataset and report (default: out/campaign)")
    q.add_argument("--workers", type=int, help="LocalCluster workers (default: one per core)")
    q.add_argument("--fmus", type=pathlib.Path, default=running.DEFAULT_FMUS,
                   help=f"the packaged FMUs (default: {running.DEFAULT_FMUS})")
    q.add_argument("--syncfmu", default=str(running.DEFAULT_SYNCFMU), help="the syncfmu binary")
    q.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        if args.command == "run":
            campaign = spec.load(args.file)
            if args.engine:
                campaign.engine = args.engine
            out = args.out or pathlib.Path("out/campaigns") / campaign.name
            counts = running.run(campaign, out, scheduler=args.scheduler, workers=args.workers, fmus_dir=args.fmus,
                                 fmus_on_workers=args.fmus_on_workers, syncfmu=args.syncfmu,
                                 progress=not args.quiet)
            print(f"{campaign.name}: {counts['rows']} cases in {out} ({counts['batches']} batches: "
                  f"{counts['already_done']} already done, {counts['ran']} run now)")
        elif args.command == "report":
            from . import report
            # Beside the dataset, not in it: a folder of PNGs and HTML inside would make the dataset unreadable
            # as one (pandas.read_parquet(DATASET) fails on the files that are not Parquet).
            default = args.dataset.with_name(args.dataset.name + "-report")
            page = report.write(args.dataset, args.out or default)
            print(f"wrote {page}")
        else:
            from . import report
            campaign = spec.load(BUILTIN)
            dataset = args.out / "dataset"
            running.run(campaign, dataset, workers=args.workers, fmus_dir=args.fmus, syncfmu=args.syncfmu,
                        progress=not args.quiet)
            # The main job writes the reproduction report beside the campaign's folder (out/report.html).
            page = report.write(dataset, args.out, back="../report.html")
            print(report.summary_line(dataset))
            print(f"wrote {page}")
    except (spec.CampaignError, running.DatasetError, FileNotFoundError) as e:
        print(f"campaign: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print("campaign: interrupted; run the same command again to resume", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())
