"""The batch engine: runs a list of throws in worker processes, or on a Ray cluster.

Each worker builds a diagram once per (scenario, pipeline) and reuses it for every throw
it runs; a pydrake diagram cannot be pickled, so only jobs and records cross between
processes. Every finished throw is appended to the journal at once (flushed, fsynced),
and a re-run skips the throws the journal holds. A worker that dies mid-throw is
replaced and its throw retried once; if it dies again the throw gets an error record
and the run goes on.
"""

from __future__ import annotations

import multiprocessing
import os
import socket
import traceback
from collections import OrderedDict, deque
from collections.abc import Callable
from multiprocessing.connection import wait

from tqdm import tqdm

from drake_catch.arguments import UsageError
from drake_catch.cell import build_cell
from drake_catch.experiments.jobs import ThrowJob
from drake_catch.experiments.journal import Journal
from drake_catch.experiments.records import error_record, experiment_record, scenario_sha256

# Diagrams a worker keeps built (a sweep visits many scenarios) [cells].
_MAX_CELLS_PER_WORKER = 4
MAX_ATTEMPTS = 2  # a throw whose worker died is retried once

JobFunction = Callable[[ThrowJob, dict], dict]


def default_workers() -> int:
    return os.cpu_count() or 1


def build_job_cell(job: ThrowJob):
    """The diagram a job runs on."""
    return build_cell(job.scenario())


def simulate_job(job: ThrowJob, cells: dict) -> dict:
    """Simulates one throw on a cached cell and returns its experiment record."""
    cell = cells.get(job.cell_key)
    if cell is None:
        cell = build_job_cell(job)
        cells[job.cell_key] = cell
        while len(cells) > _MAX_CELLS_PER_WORKER:
            cells.pop(next(iter(cells)))
    throw = cell.sample_throw(job.distance_m, job.seed)
    return experiment_record(job, throw, cell.simulate(throw), cell.scenario)


def _scenario_hash(job: ThrowJob) -> str | None:
    """The hash of the job's scenario, or None when the scenario cannot be built."""
    try:
        return scenario_sha256(job.scenario())
    except Exception:
        return None


def run_guarded(function: JobFunction, job: ThrowJob, cells: dict) -> dict:
    """The job's record, or an error record if the throw raised (the run goes on)."""
    try:
        return function(job, cells)
    except Exception as error:  # A failed throw is recorded, not fatal.
        lines = str(error).strip().splitlines()
        message = f"{type(error).__name__}: {lines[0] if lines else ''}".strip()
        record = error_record(job, message, _scenario_hash(job))
        record["traceback"] = traceback.format_exc(limit=4)
        return record


def _worker_loop(connection, function: JobFunction) -> None:
    cells: dict = OrderedDict()
    while True:
        job = connection.recv()
        if job is None:
            return
        connection.send(run_guarded(function, job, cells))


class _Worker:
    def __init__(self, context, function: JobFunction):
        self.connection, child = context.Pipe()
        self.process = context.Process(target=_worker_loop, args=(child, function),
                                       daemon=True)
        self.process.start()
        child.close()
        self.job: ThrowJob | None = None

    def stop(self) -> None:
        try:
            self.connection.send(None)
        except (BrokenPipeError, OSError):
            pass
        self.process.join(timeout=5)
        if self.process.is_alive():
            self.process.kill()


def _died_record(job: ThrowJob, detail: str) -> dict:
    return error_record(job, f"worker died twice during this throw ({detail})",
                        _scenario_hash(job))


def _run_local(jobs: list[ThrowJob], function: JobFunction, workers: int,
               on_record: Callable[[dict], None]) -> None:
    context = multiprocessing.get_context("spawn")
    pending = deque(jobs)
    attempts: dict[str, int] = {}
    pool = [_Worker(context, function) for _ in range(min(workers, len(jobs)))]
    try:
        while pending or any(w.job is not None for w in pool):
            for worker in pool:
                if worker.job is None and pending:
                    worker.job = pending.popleft()
                    attempts[worker.job.key] = attempts.get(worker.job.key, 0) + 1
                    worker.connection.send(worker.job)
            busy = [w for w in pool if w.job is not None]
            ready = wait([w.connection for w in busy] + [w.process.sentinel for w in busy])
            for index, worker in enumerate(list(pool)):
                if worker.job is None:
                    continue
                if worker.connection in ready:
                    try:
                        record = worker.connection.recv()
                    except (EOFError, OSError):
                        record = None
                    if record is not None:
                        worker.job = None
                        on_record(record)
                        continue
                elif worker.process.sentinel not in ready:
                    continue
                # The worker died mid-throw: replace it; retry the throw once.
                worker.process.join(timeout=5)
                job, code = worker.job, worker.process.exitcode
                pool[index] = _Worker(context, function)
                if attempts[job.key] < MAX_ATTEMPTS:
                    pending.appendleft(job)
                else:
                    on_record(_died_record(job, f"exit code {code}"))
    finally:
        for worker in pool:
            if worker.job is not None:
                worker.process.kill()
            worker.stop()


class _RayWorker:
    """A Ray actor that keeps its built diagrams between throws."""

    def __init__(self, function: JobFunction):
        self._function = function
        self._cells: dict = OrderedDict()

    def run(self, job: ThrowJob) -> dict:
        return run_guarded(self._function, job, self._cells)


def connect_ray(address: str):
    """Connects to the Ray cluster at `address` ('auto': the running one); UsageError if not."""
    try:
        import ray
    except ImportError:
        raise UsageError("--ray needs Ray: pip install 'drake-catch[ray]'") from None
    if ray.is_initialized():
        return ray
    if address != "auto" and not address.startswith("ray://"):
        host, _, port = address.rpartition(":")
        if not host or not port.isdigit():
            raise UsageError(f"--ray {address}: expected auto or HOST:PORT")
        try:
            socket.create_connection((host, int(port)), timeout=5).close()
        except OSError as error:
            raise UsageError(f"--ray {address}: no Ray cluster answers there "
                             f"({error.strerror or error})") from None
    try:
        ray.init(address=address, include_dashboard=False, log_to_driver=False,
                 logging_level="ERROR", configure_logging=True)
    except (ConnectionError, RuntimeError, ValueError) as error:
        lines = str(error).strip().splitlines()
        raise UsageError(f"--ray {address}: cannot connect "
                         f"({lines[0] if lines else type(error).__name__})") from None
    return ray


def _run_ray(jobs: list[ThrowJob], function: JobFunction, address: str, workers: int | None,
             on_record: Callable[[dict], None]) -> None:
    ray = connect_ray(address)
    from ray.exceptions import RayActorError

    actor_class = ray.remote(num_cpus=1, max_restarts=0)(_RayWorker)
    count = workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
    actors = [actor_class.remote(function) for _ in range(min(count, len(jobs)))]
    pending = deque(jobs)
    attempts: dict[str, int] = {}
    in_flight: dict = {}

    def submit(actor) -> None:
        job = pending.popleft()
        attempts[job.key] = attempts.get(job.key, 0) + 1
        in_flight[actor.run.remote(job)] = (actor, job)

    try:
        for actor in actors:
            if pending:
                submit(actor)
        while in_flight:
            [done], _ = ray.wait(list(in_flight), num_returns=1)
            actor, job = in_flight.pop(done)
            try:
                on_record(ray.get(done))
            except RayActorError as error:
                ray.kill(actor)
                actor = actor_class.remote(function)
                actors.append(actor)
                if attempts[job.key] < MAX_ATTEMPTS:
                    pending.appendleft(job)
                else:
                    lines = str(error).strip().splitlines()
                    detail = lines[0][:200] if lines else type(error).__name__
                    on_record(_died_record(job, f"{type(error).__name__}: {detail}"))
            if pending:
                submit(actor)
    finally:
        for actor in actors:
            ray.kill(actor)


def run_jobs(jobs: list[ThrowJob], journal: Journal, *, workers: int | None = None,
             ray_address: str | None = None, progress: bool = True,
             description: str = "throws", function: JobFunction = simulate_job) -> list[dict]:
    """Runs the jobs the journal does not hold yet; returns every job's record, in order."""
    keys = [job.key for job in jobs]
    if len(set(keys)) != len(keys):
        raise ValueError("jobs must have unique keys")
    records = {record["job"]: record for record in journal.load()}
    todo = [job for job in jobs if job.key not in records]
    wanted = set(keys)
    caught = sum(bool(r.get("caught")) for k, r in records.items() if k in wanted)
    finished = len(jobs) - len(todo)
    bar = tqdm(total=len(jobs), initial=finished, unit="throw", desc=description,
               disable=not progress, dynamic_ncols=True, leave=True)

    def on_record(record: dict) -> None:
        nonlocal caught, finished
        journal.append(record)
        records[record["job"]] = record
        caught += bool(record.get("caught"))
        finished += 1
        bar.set_postfix_str(f"caught {caught}/{finished} ({100 * caught / finished:.0f} %)",
                            refresh=False)
        bar.update(1)

    try:
        if todo:
            if ray_address is not None:
                _run_ray(todo, function, ray_address, workers, on_record)
            else:
                _run_local(todo, function, workers or default_workers(), on_record)
    finally:
        bar.close()
    return [records[key] for key in keys]
