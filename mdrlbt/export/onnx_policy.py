"""An exported brain acting through onnxruntime, in the learners' own terms (``act``).

``OnnxPolicy`` answers a batch of decision requests as a learner does (``Decision``:
actions and their log-probabilities): greedy actions are the file's ``deterministic_*``
output; a sample takes its noise from the evaluation's per-episode streams (``ActionNoise``)
applied to the file's masked logits or mean and log standard deviation exactly as the
learner applies its own (``mdrlbt.rl.sampling``), so a stochastic evaluation draws the same
noise whichever backend acts. Without such noise it samples with the file's own
``Multinomial`` or ``RandomNormalLike``. One onnxruntime thread: MuJoCo's threads step the
world meanwhile (as numpy's BLAS is held to one).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from mdrlbt.export import onnx_graph as names
from mdrlbt.rl.inference import Head
from mdrlbt.rl.numpy_sampling import (
    ActionNoise,
    check_mask,
    numpy_gaussian_log_prob,
    numpy_gumbel_max,
    numpy_squashed_gaussian,
)
from mdrlbt.rl.transitions import Decision


class OnnxPolicy:
    """``model``: an exported brain's file, or its serialized bytes."""

    def __init__(self, model: bytes | str | Path) -> None:
        import onnxruntime

        serialized = model if isinstance(model, bytes) else Path(model).read_bytes()
        options = onnxruntime.SessionOptions()
        options.intra_op_num_threads = 1
        options.inter_op_num_threads = 1
        # no thread may spin waiting for the next run: MuJoCo's threads step the world then
        options.add_session_config_entry("session.intra_op.allow_spinning", "0")
        options.add_session_config_entry("session.inter_op.allow_spinning", "0")
        # the file as it is tells its head and sizes; the session that acts also outputs the
        # intermediate values sampling needs, which depend on the head
        probe = onnxruntime.InferenceSession(
            serialized, options, providers=["CPUExecutionProvider"]
        )
        head = probe.get_modelmeta().custom_metadata_map.get(names.HEAD_KEY)
        if head is None:
            raise ValueError(f"its metadata has no {names.HEAD_KEY!r} entry")
        self.head = Head(head)
        self.discrete = self.head is Head.CATEGORICAL
        inputs = {value.name: value.shape for value in probe.get_inputs()}
        outputs = {value.name: value.shape for value in probe.get_outputs()}
        self.obs_size = int(inputs[names.OBSERVATIONS][1])
        if self.discrete:
            self.action_size = int(inputs[names.ACTION_MASKS][1])
            self._greedy = [names.DETERMINISTIC_DISCRETE, names.ACTION_LOG_PROBABILITIES]
            self._sampling = [names.ACTION_LOG_PROBABILITIES]
            self._own_sample = names.DISCRETE_ACTIONS
        else:
            self.action_size = int(outputs[names.DETERMINISTIC_CONTINUOUS][1])
            self._greedy = [names.DETERMINISTIC_CONTINUOUS, names.ACTION_MEAN, names.ACTION_LOG_STD]
            self._sampling = [names.ACTION_MEAN, names.ACTION_LOG_STD]
            self._own_sample = names.CONTINUOUS_ACTIONS
        self.session = onnxruntime.InferenceSession(
            names.with_outputs(serialized, self._sampling),
            options,
            providers=["CPUExecutionProvider"],
        )
        if self.discrete:
            self._all_allowed = np.ones((0, self.action_size), dtype=np.float32)

    def _feed(self, obs: np.ndarray, mask: np.ndarray | None) -> dict[str, np.ndarray]:
        feed = {names.OBSERVATIONS: np.ascontiguousarray(obs, dtype=np.float32)}
        if self.discrete:
            if mask is None:
                if self._all_allowed.shape[0] < obs.shape[0]:
                    self._all_allowed = np.ones((obs.shape[0], self.action_size), np.float32)
                feed[names.ACTION_MASKS] = self._all_allowed[: obs.shape[0]]
            else:
                check_mask(mask)
                feed[names.ACTION_MASKS] = mask.astype(np.float32)
        return feed

    def act(
        self,
        obs: np.ndarray,
        mask: np.ndarray | None = None,
        deterministic: bool = False,
        noise: ActionNoise | None = None,
    ) -> Decision:
        """Answer ``B`` requests (``mask[B, A]``: True = allowed) in one run of the graph."""
        feed = self._feed(obs, mask)
        if deterministic:
            actions, *values = self.session.run(self._greedy, feed)
        elif noise is None:
            actions, *values = self.session.run([self._own_sample, *self._sampling], feed)
        else:
            values = self.session.run(self._sampling, feed)
            actions = None
        if self.discrete:
            return self._categorical(values[0], actions, noise)
        return self._continuous(values[0], values[1], actions, noise, deterministic)

    def _categorical(
        self, log_probs_all: np.ndarray, actions: np.ndarray | None, noise: ActionNoise | None
    ) -> Decision:
        if actions is not None:  # greedy, or the graph's own sample
            chosen = actions[:, 0]
        else:
            assert noise is not None
            chosen = numpy_gumbel_max(log_probs_all, noise.uniform(log_probs_all.shape))
        log_probs = log_probs_all[np.arange(chosen.shape[0]), chosen]
        return Decision(chosen, log_probs)

    def _continuous(
        self,
        mean: np.ndarray,
        log_std: np.ndarray,
        actions: np.ndarray | None,
        noise: ActionNoise | None,
        deterministic: bool,
    ) -> Decision:
        rows = mean.shape[0]
        squashed = self.head is Head.SQUASHED_GAUSSIAN
        if deterministic:
            if squashed:
                return Decision(actions, np.zeros(rows, dtype=np.float32))
            return Decision(mean, numpy_gaussian_log_prob(mean, log_std, mean))
        if actions is not None:  # the graph's own sample: its noise is not known here
            return Decision(actions, np.zeros(rows, dtype=np.float32))
        assert noise is not None
        normal = noise.normal(mean.shape).astype(np.float32)
        if squashed:  # the graph's log_std is clipped already, as the learner clips it
            return Decision(*numpy_squashed_gaussian(mean, log_std, normal))
        sample = mean + normal * np.exp(log_std)
        return Decision(sample, numpy_gaussian_log_prob(mean, log_std, sample))
