"""`gs tune`: Optuna searches parameter settings, each trial a campaign over the training mazes
and seeds, minimising the mean whole-contest time subject to every run succeeding; the best
feasible setting is then run beside the defaults on separate validation mazes.

The tune file (TOML) is a campaign file whose `mazes` is split into `training` and
`validation`, with the search space and the number of trials:

    board = "emulator"
    training = ["corpus-01", "corpus-02"]
    validation = ["corpus-03", "corpus-04"]
    seeds = [0, 1]
    trials = 20
    sampler_seed = 0              # the same seed proposes the same trials: a restart resumes
    [search]                      # names from the schema; ranges inside the schema's
    profile_max_pwm = {from = 100, to = 200}
    turn_max_pwm = {from = 60, to = 120}
    kp_straight = "schema"        # the schema's whole range
    [fixed]                       # the same in every trial (and in the validation's "tuned")
    profile_accel_pwm = 1.0

Every trial's rows go into the same results.csv (cells are keyed by their parameter values, so
a trial already run is not run again); trial 0 is the defaults.
"""
from __future__ import annotations

import math
import statistics
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from protocol.schema import PARAM_BY_NAME, PARAMS

from groundstation.campaign.spec import (RESERVED_PARAMS, CampaignError, CampaignSpec,
                                         parse_campaign)

TUNE_KEYS = ("training", "validation", "trials", "sampler_seed", "search", "fixed")
CAMPAIGN_KEYS = ("name", "board", "firmware", "step_ms", "seeds", "modes", "algorithms",
                 "output", "timeouts")


@dataclass
class TuneSpec:
    path: Path
    training: CampaignSpec
    validation: CampaignSpec
    trials: int
    sampler_seed: int
    search: dict[str, tuple[float, float, bool]]     # name -> (low, high, integer)
    fixed: dict[str, float]
    output: Path


def load_tune(path: str | Path) -> TuneSpec:
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text())
    except OSError as error:
        raise CampaignError(f"{path}: cannot read the tune file ({error.strerror})") from None
    except tomllib.TOMLDecodeError as error:
        raise CampaignError(f"{path}: not valid TOML: {error}") from None
    for key in data:
        if key not in TUNE_KEYS + CAMPAIGN_KEYS:
            raise CampaignError(f"{path}: key {key} = {data[key]!r}: unknown key (known: "
                                f"{', '.join(TUNE_KEYS + CAMPAIGN_KEYS)})")
    for key in ("training", "validation", "search"):
        if key not in data:
            raise CampaignError(f"{path}: key {key} is missing")
    base = {k: v for k, v in data.items() if k in CAMPAIGN_KEYS}
    fixed_table = data.get("fixed", {})
    common = dict(base, settings={"fixed": fixed_table} if fixed_table else {"default": {}})
    training = parse_campaign(dict(common, mazes=data["training"]), path)
    validation = parse_campaign(dict(common, mazes=data["validation"]), path)
    overlap = {m.label for m in training.mazes} & {m.label for m in validation.mazes}
    if overlap:
        raise CampaignError(f"{path}: key validation = {data['validation']!r}: shares "
                            f"{', '.join(sorted(overlap))} with training; validate on other mazes")
    fixed = next(iter(training.settings.values()))
    trials = data.get("trials", 20)
    if not isinstance(trials, int) or isinstance(trials, bool) or trials < 1:
        raise CampaignError(f"{path}: key trials = {trials!r}: a whole number >= 1")
    sampler_seed = data.get("sampler_seed", 0)
    if not isinstance(sampler_seed, int) or isinstance(sampler_seed, bool):
        raise CampaignError(f"{path}: key sampler_seed = {sampler_seed!r}: a whole number")
    return TuneSpec(path, training, validation, trials, sampler_seed,
                    _search(path, data["search"], fixed), fixed, training.output)


def _search(path, table, fixed) -> dict[str, tuple[float, float, bool]]:
    if not isinstance(table, dict) or not table:
        raise CampaignError(f"{path}: key search = {table!r}: a table of parameter = range")
    space = {}
    for name, value in table.items():
        key = f"search.{name}"
        spec = PARAM_BY_NAME.get(name)
        if spec is None:
            raise CampaignError(f"{path}: key {key} = {value!r}: {name} is no parameter of "
                                "the schema")
        if name in RESERVED_PARAMS or name in fixed:
            raise CampaignError(f"{path}: key {key} = {value!r}: {name} is "
                                f"{'fixed' if name in fixed else 'set by the campaign itself'}")
        if value == "schema":
            low, high = spec.min, spec.max
        elif isinstance(value, dict) and set(value) == {"from", "to"}:
            low, high = value["from"], value["to"]
        else:
            raise CampaignError(f"{path}: key {key} = {value!r}: give {{from = A, to = B}} or "
                                "\"schema\"")
        for bound in (low, high):
            if isinstance(bound, bool) or not isinstance(bound, (int, float)) \
                    or not spec.min <= bound <= spec.max:
                raise CampaignError(f"{path}: key {key} = {value!r}: the bounds must be numbers "
                                    f"inside {name}'s range {spec.min:g}..{spec.max:g}")
        if not low < high:
            raise CampaignError(f"{path}: key {key} = {value!r}: from must be below to")
        space[name] = (float(low), float(high), spec.type != "F32")
    return space


@dataclass
class TrialResult:
    number: int
    params: dict[str, float]
    runs: int
    failures: int
    mean_contest_s: float | None
    rows: list = field(default_factory=list, repr=False)

    @property
    def feasible(self) -> bool:
        return self.runs > 0 and self.failures == 0


def _score(rows: list[dict], timeout_s: float) -> tuple[float, int]:
    """(mean contest time, failed runs); a failed run counts as the whole timeout."""
    times = [r["contest_s"] if r["success"] and r["contest_s"] is not None else timeout_s
             for r in rows]
    return statistics.fmean(times), sum(not r["success"] for r in rows)


def run_trials(spec: TuneSpec, executor, progress: bool = True, say=print) -> list[TrialResult]:
    import optuna

    from groundstation.campaign.runner import run_campaign

    import warnings

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)

    def constraints(trial) -> list[float]:
        return [float(trial.user_attrs.get("failures", 1))]

    sampler = optuna.samplers.TPESampler(seed=spec.sampler_seed, constraints_func=constraints)
    study = optuna.create_study(direction="minimize", sampler=sampler)
    defaults = {name: PARAM_BY_NAME[name].default for name in spec.search}
    study.enqueue_trial(defaults)
    results: list[TrialResult] = []
    timeout_s = spec.training.timeouts["sim_s"]

    def objective(trial) -> float:
        params = dict(spec.fixed)
        for name, (low, high, integer) in spec.search.items():
            value = float(trial.suggest_int(name, int(math.ceil(low)), int(high))
                          if integer else trial.suggest_float(name, low, high))
            # as the board holds it (whole 2^-frac_bits steps): what the trial runs is what the
            # result file says and what `gs params load` puts on the board
            params[name] = PARAM_BY_NAME[name].held(value)
        label = f"trial-{trial.number:03d}"
        campaign = _with_settings(spec.training, {label: params})
        done = run_campaign(campaign, executor, spec.output, progress=progress)
        mean_s, failures = _score(done.rows, timeout_s)
        trial.set_user_attr("failures", failures)
        results.append(TrialResult(trial.number, params, len(done.rows), failures, mean_s,
                                   done.rows))
        say(f"trial {trial.number}: {_describe(params, spec.search)} -> "
            f"{len(done.rows) - failures}/{len(done.rows)} succeeded, mean contest "
            f"{mean_s:.1f} s{' (ran ' + str(done.ran) + ')' if done.skipped else ''}")
        return mean_s

    study.optimize(objective, n_trials=spec.trials)
    return results


def _describe(params: dict, search: dict) -> str:
    return ", ".join(f"{name}={params[name]:g}" for name in search)


def _with_settings(spec: CampaignSpec, settings: dict) -> CampaignSpec:
    from dataclasses import replace
    return replace(spec, settings=settings)


def best_trial(results: list[TrialResult]) -> TrialResult | None:
    feasible = [r for r in results if r.feasible]
    return min(feasible, key=lambda r: (r.mean_contest_s, r.number)) if feasible else None


def validate(spec: TuneSpec, best: TrialResult, executor, progress: bool = True):
    """The defaults (with the fixed parameters) and the tuned setting on the validation mazes."""
    from groundstation.campaign.runner import run_campaign

    campaign = _with_settings(spec.validation, {"defaults": dict(spec.fixed),
                                                 "tuned": dict(best.params)})
    return run_campaign(campaign, executor, spec.output / "validation", progress=progress)


def tuned_file_values(spec: TuneSpec, best: TrialResult) -> dict[str, float]:
    """What the parameter file holds: the searched and fixed parameters of the best trial."""
    order = [p.name for p in PARAMS]
    return {name: best.params[name] for name in order if name in best.params}


def write_history_plots(results: list[TrialResult], folder: Path,
                        search: dict) -> list[Path]:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder.mkdir(parents=True, exist_ok=True)
    written = []
    figure, axes = plt.subplots(figsize=(6, 3.5))
    numbers = [r.number for r in results]
    axes.plot(numbers, [r.mean_contest_s for r in results], "o", color="#888",
              label="trial (mean contest s; failed runs count as the timeout)")
    feasible = [r for r in results if r.feasible]
    axes.plot([r.number for r in feasible], [r.mean_contest_s for r in feasible], "o",
              color="#3a7", label="every run succeeded")
    best, best_numbers, best_values = math.inf, [], []
    for r in results:
        if r.feasible and r.mean_contest_s < best:
            best = r.mean_contest_s
        if best < math.inf:
            best_numbers.append(r.number)
            best_values.append(best)
    if best_numbers:
        axes.step(best_numbers, best_values, where="post", color="#c33", label="best so far")
    axes.set_xlabel("trial")
    axes.set_ylabel("mean contest time (simulated s)")
    axes.set_title("tuning history")
    axes.legend(fontsize=7)
    figure.tight_layout()
    path = folder / "tuning_history.png"
    figure.savefig(path, dpi=100)
    plt.close(figure)
    written.append(path)
    names = list(search)
    figure, all_axes = plt.subplots(1, len(names), figsize=(3 * len(names) + 1, 3),
                                    squeeze=False)
    for axes, name in zip(all_axes[0], names):
        axes.scatter([r.params[name] for r in results], [r.mean_contest_s for r in results],
                     c=["#3a7" if r.feasible else "#c33" for r in results], s=14)
        axes.set_xlabel(name)
        axes.set_ylabel("mean contest s")
    figure.tight_layout()
    path = folder / "tuning_parameters.png"
    figure.savefig(path, dpi=100)
    plt.close(figure)
    written.append(path)
    return written
