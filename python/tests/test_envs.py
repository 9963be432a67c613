"""The Gymnasium environments: every id and every driveline passes Gymnasium's own checker, seeded
episodes repeat bit for bit, the vector env's cars are the single envs bit for bit (next-step
autoreset included), the options are checked, the actions act (and do nothing on SA and OD),
frames are drawn, and a cross-entropy search of a linear feedback policy beats the passive car.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import tvdsim  # noqa: E402  (registers the environments)
from tvdsim.envs import ENV_IDS  # noqa: E402

DRIVELINES = ("SA", "OD", "SPC-TVD", "STC-TVD", "Rav-TVD")
#: Short episodes for the tests that only need some steps of each.
SHORT = {
    "tvdsim/YawTrack-v0": {"episode_s": 1.0, "speed_kmh": 60.0},
    "tvdsim/SineDwell-v0": {"speed_kmh": 60.0},
    "tvdsim/DoubleLaneChange-v0": {"speed_kmh": 50.0},
}


def bits(x) -> np.ndarray:
    a = np.asarray(x)
    return a.astype(np.float64).view(np.uint64) if a.dtype.kind == "f" else a


def make(env_id, **kw):
    return gymnasium.make(env_id, **{**SHORT[env_id], **kw})


def test_the_environments_are_registered_on_import():
    for env_id in ENV_IDS:
        assert env_id in gymnasium.registry
        spec = gymnasium.registry[env_id]
        assert spec.vector_entry_point is not None


@pytest.mark.parametrize("driveline", DRIVELINES)
@pytest.mark.parametrize("env_id", ENV_IDS)
def test_check_env_passes_for_every_id_and_driveline(env_id, driveline):
    env = make(env_id, driveline=driveline, render_mode="rgb_array")
    # Gymnasium's checker: spaces, reset and step signatures and types, seeding determinism,
    # observations in the space, render.
    check_env(env.unwrapped, skip_render_check=False)
    obs, _ = env.reset(seed=3)
    assert obs.dtype == np.float32 and env.observation_space.contains(obs)
    assert np.all(np.isfinite(env.observation_space.low)) and np.all(np.isfinite(env.observation_space.high))
    env.close()


def run_episode(env, seed, actions):
    obs, info = env.reset(seed=seed)
    out = [obs]
    rewards, ends = [], []
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append(obs)
        rewards.append(r)
        ends.append((term, trunc))
        if term or trunc:
            break
    return np.array(out), np.array(rewards), ends


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_a_seeded_reset_with_the_same_actions_repeats_the_episode_bit_for_bit(env_id):
    env = make(env_id)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, size=(600,) + env.action_space.shape).astype(np.float32)
    a = run_episode(env, 11, actions)
    b = run_episode(env, 11, actions)
    c = run_episode(env, 12, actions)
    assert np.array_equal(bits(a[0]), bits(b[0])) and np.array_equal(bits(a[1]), bits(b[1]))
    assert a[2] == b[2] and (a[2][-1][0] or a[2][-1][1])
    if env_id != "tvdsim/DoubleLaneChange-v0":  # the lane change draws nothing from the seed
        assert not np.array_equal(a[0][: len(c[0])][:50], c[0][:50])


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_the_vector_env_is_n_single_envs_bit_for_bit_with_next_step_autoreset(env_id):
    n = 3
    kw = SHORT[env_id]
    venv = gymnasium.make_vec(env_id, num_envs=n, vectorization_mode="vector_entry_point", **kw)
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    singles = [gymnasium.make(env_id, **kw) for _ in range(n)]
    rng = np.random.default_rng(5)
    vobs, _ = venv.reset(seed=40)
    sobs = np.stack([e.reset(seed=40 + i)[0] for i, e in enumerate(singles)])
    assert np.array_equal(bits(vobs), bits(sobs))
    needs_reset = np.zeros(n, dtype=bool)
    ended = np.zeros(n, dtype=int)
    after_all_ended = 0
    for step in range(2000):
        if ended.min() > 0:
            # on past every car's first autoreset, into its second episode
            after_all_ended += 1
            if after_all_ended > 30:
                break
        actions = rng.uniform(-1, 1, size=(n,) + venv.single_action_space.shape).astype(np.float32)
        vobs, vrew, vterm, vtrunc, _ = venv.step(actions)
        for i, e in enumerate(singles):
            if needs_reset[i]:
                # next-step autoreset: this step is the new episode's first observation
                o, _ = e.reset()
                r, term, trunc = 0.0, False, False
            else:
                o, r, term, trunc, _ = e.step(actions[i])
            assert np.array_equal(bits(vobs[i]), bits(o)), (step, i)
            assert bits(vrew[i]) == bits(np.float64(r)), (step, i)
            assert (bool(vterm[i]), bool(vtrunc[i])) == (term, trunc), (step, i)
            needs_reset[i] = term or trunc
            ended[i] += term or trunc
    assert ended.min() >= 1 and after_all_ended > 30  # every car went through an autoreset
    venv.close()


def test_the_same_step_autoreset_is_the_single_envs_reset_in_the_step_that_ended():
    n, kw = 3, SHORT["tvdsim/YawTrack-v0"]
    venv = gymnasium.make_vec("tvdsim/YawTrack-v0", num_envs=n, vectorization_mode="vector_entry_point",
                              autoreset_mode="same_step", **kw)
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.SAME_STEP
    singles = [gymnasium.make("tvdsim/YawTrack-v0", **kw) for _ in range(n)]
    vobs, _ = venv.reset(seed=7)
    for i, e in enumerate(singles):
        assert np.array_equal(bits(vobs[i]), bits(e.reset(seed=7 + i)[0]))
    rng = np.random.default_rng(3)
    resets = 0
    for step in range(120):  # 1 s episodes: two resets a car
        actions = rng.uniform(-1, 1, size=(n, 1)).astype(np.float32)
        vobs, vrew, vterm, vtrunc, info = venv.step(actions)
        for i, e in enumerate(singles):
            o, r, term, trunc, _ = e.step(actions[i])
            assert bits(vrew[i]) == bits(np.float64(r)) and (vterm[i], vtrunc[i]) == (term, trunc)
            if term or trunc:
                assert info["_final_obs"][i] and np.array_equal(bits(info["final_obs"][i]), bits(o))
                o, _ = e.reset()
                resets += 1
            assert np.array_equal(bits(vobs[i]), bits(o)), (step, i)
    assert resets >= 2 * n


def test_the_sine_with_dwell_runs_the_regulations_series_at_increasing_amplitude():
    env = gymnasium.make("tvdsim/SineDwell-v0", series="increasing")
    task = env.unwrapped.task
    a = task.amplitude_a_deg()
    # A of the single-track model: 15.1 degrees, below the 18.7 the engine's slowly increasing
    # steer measures for this car (scenes/maneuvers/slowly_increasing_steer.ron): the linear
    # model has none of the load transfer that makes the car understeer more at 0.3 g
    assert 14.0 < a < 18.7, a
    seen = []
    env.reset(seed=1)
    for _ in range(13):
        seen.append(abs(task.signed_amplitude_deg[0]) / a)
        env.reset()
    assert np.allclose(seen, [1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0, 6.5, 1.5, 2.0])
    env.reset(seed=1)  # a seeded reset starts the series over
    assert abs(task.signed_amplitude_deg[0]) / a == pytest.approx(1.5)
    with pytest.raises(ValueError, match="series=.*increasing"):
        gymnasium.make("tvdsim/SineDwell-v0", series="up")


def test_a_nan_action_is_a_value_error_naming_the_action():
    env = gymnasium.make("tvdsim/YawTrack-v0")
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"action\[0\] = NaN"):
        env.step(np.array([np.nan], dtype=np.float32))
    venv = gymnasium.make_vec("tvdsim/YawTrack-v0", num_envs=2, vectorization_mode="vector_entry_point")
    venv.reset(seed=0)
    with pytest.raises(ValueError, match=r"car 1: action\[0\] = NaN"):
        venv.step(np.array([[0.0], [np.nan]], dtype=np.float32))


def test_options_are_checked_and_name_what_is_allowed():
    with pytest.raises(ValueError, match="driveline=.*Rav-TVD"):
        gymnasium.make("tvdsim/YawTrack-v0", driveline="LSD")
    with pytest.raises(ValueError, match="surface=.*split_mu"):
        gymnasium.make("tvdsim/YawTrack-v0", surface="gravel")
    with pytest.raises(ValueError, match="control_hz=30 .*50"):
        gymnasium.make("tvdsim/YawTrack-v0", control_hz=30)
    with pytest.raises(ValueError, match="action=.*yaw_moment"):
        gymnasium.make("tvdsim/YawTrack-v0", action="torque")
    with pytest.raises(ValueError, match="speed_kmh"):
        gymnasium.make("tvdsim/YawTrack-v0", speed_kmh=float("nan"))
    env = gymnasium.make("tvdsim/YawTrack-v0", driveline="rav_tvd", surface="split_mu", control_hz=100,
                         action="actuators", speed_kmh=50.0, episode_s=0.5)
    assert env.action_space.shape == (2,)
    obs, _ = env.reset(seed=0)
    obs, *_ = env.step(np.array([1.0, -1.0], dtype=np.float32))
    assert env.unwrapped.task.ticks == 2
    assert env.unwrapped.simulator.scene.driveline == "Rav-TVD"


@pytest.mark.parametrize("surface", ("dry", "wet", "snow", "ice", "split_mu"))
def test_every_surface_starts_its_episodes_at_speed_on_the_start_line(surface):
    env = gymnasium.make("tvdsim/YawTrack-v0", surface=surface, episode_s=1.0)
    obs, info = env.reset(seed=0)
    # the launch, slower where the road is slippery, reaches the speed and holds the line
    assert abs(obs[5] * 3.6 - 80.0) < 0.5, obs
    assert abs(obs[1]) < 0.01 and abs(info["t_s"]) < 0.005
    task = env.unwrapped.task
    assert task.launch_accel_mps2 == pytest.approx({"dry": 1.5, "wet": 1.5, "snow": 0.75}.get(surface, 0.3))
    row = env.unwrapped.simulator.state()
    assert abs(row["y_m"]) < 0.05 and abs(row["heading_deg"]) < 0.2, (row["y_m"], row["heading_deg"])
    # the road under the wheels is the surface's (split-mu: ice on the left, dry on the right)
    mu = [row[f"{w}_mu_scale"] for w in ("fl", "fr", "rl", "rr")]
    assert mu == {"dry": [1.0] * 4, "wet": [0.7] * 4, "snow": [0.25] * 4, "ice": [0.1] * 4,
                  "split_mu": [0.1, 1.0, 0.1, 1.0]}[surface], mu


def yaw_rate_after(env, action, steps=100, seed=2):
    env.reset(seed=seed)
    for _ in range(steps):
        obs, *_ = env.step(np.full(env.action_space.shape, action, dtype=np.float32))
    return float(obs[2])


@pytest.mark.parametrize("driveline", ("SPC-TVD", "STC-TVD", "Rav-TVD"))
def test_a_yaw_moment_action_yaws_a_tvd_car_its_way(driveline):
    env = gymnasium.make("tvdsim/YawTrack-v0", driveline=driveline, profile="ramp", speed_kmh=60.0)
    left, none, right = (yaw_rate_after(env, a) for a in (1.0, 0.0, -1.0))
    # 2 s into the ramp, with the whole envelope (Rav-TVD 279 N m, SPC-TVD 697, STC-TVD 1045)
    assert left > none + 0.01 and right < none - 0.01, (left, none, right)


@pytest.mark.parametrize("driveline", ("SA", "OD"))
def test_on_sa_and_od_the_action_changes_nothing(driveline):
    env = gymnasium.make("tvdsim/YawTrack-v0", driveline=driveline, speed_kmh=60.0)
    rng = np.random.default_rng(1)
    a = run_episode(env, 4, rng.uniform(-1, 1, size=(100, 1)).astype(np.float32))
    b = run_episode(env, 4, np.zeros((100, 1), dtype=np.float32))
    # the observation holds the previous action (entries 7, 8); everything else is the same
    assert np.array_equal(bits(a[0][:, :7]), bits(b[0][:, :7]))
    assert np.array_equal(bits(a[1]), bits(b[1]))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_rgb_array_frames_show_the_car_and_its_paths(env_id):
    env = make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(30):
        env.step(env.action_space.sample() * 0)
    frame = env.render()
    assert frame.shape == (360, 480, 3) and frame.dtype == np.uint8
    packed = np.unique(frame.reshape(-1, 3).astype(np.int64) @ np.array([1 << 16, 1 << 8, 1]))
    colours = {((c >> 16) & 255, (c >> 8) & 255, c & 255) for c in packed.tolist()}
    assert (30, 30, 30) in colours  # the car
    assert (200, 60, 50) in colours  # its path
    if env_id == "tvdsim/DoubleLaneChange-v0":
        assert (245, 130, 20) in colours  # cones
    venv = gymnasium.make_vec(env_id, num_envs=2, vectorization_mode="vector_entry_point",
                              render_mode="rgb_array", **SHORT[env_id])
    venv.reset(seed=0)
    frames = venv.render()
    assert len(frames) == 2 and frames[0].shape == (360, 480, 3)


def test_the_lane_change_counts_cones_and_ends_past_the_course():
    env = gymnasium.make("tvdsim/DoubleLaneChange-v0", speed_kmh=50.0)
    env.reset(seed=0)
    total, info, term, trunc = 0.0, {}, False, False
    while not (term or trunc):
        _, r, term, trunc, info = env.step(np.zeros(1, dtype=np.float32))
        total += r
    # the passive Rav-TVD car is clean at 50 km/h (scenes/maneuvers/double_lane_change.ron)
    assert term and not trunc and info["cones_down"] == 0, info
    fast = gymnasium.make("tvdsim/DoubleLaneChange-v0", speed_kmh=70.0)
    fast.reset(seed=0)
    term = trunc = False
    while not (term or trunc):
        _, r, term, trunc, info = fast.step(np.zeros(1, dtype=np.float32))
    assert info["cones_down"] > 0, info


def episode_trace(env, **reset):
    """(t, y, yaw rate) after every step of a zero-action episode, and the last info."""
    env.reset(seed=0, **reset)
    t, y, r = [], [], []
    term = trunc = False
    while not (term or trunc):
        _, _, term, trunc, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
        s = env.unwrapped.simulator.state()
        t.append(s["t_s"])
        y.append(s["y_m"])
        r.append(s["yaw_rate_degps"])
    return np.array(t), np.array(y), np.array(r), info


def test_the_scene_drivers_drive_as_the_engines_maneuver_runs():
    # The lane change: the environment's path follower, zero action, against `tvdsim.run` of
    # its own scene (the engine's maneuver: launch, pure pursuit, throttle released at the gate).
    env = gymnasium.make("tvdsim/DoubleLaneChange-v0", speed_kmh=55.0)
    task = env.unwrapped.task
    scene = tvdsim._native.env_scene(task.scene_ron(), task.surface)
    run = tvdsim.run(scene.with_params({"output.sample_every_s": 0.02}))
    t, y, _, info = episode_trace(env)
    ref = run.telemetry
    # the same cones down, the same path to the rounding of the episode's restored start
    assert info["cones_down"] == run.summary["metrics"]["cones_down"] > 0
    assert np.abs(y - np.interp(t, ref["t_s"], ref["y_m"])).max() < 0.01
    assert abs(t[-1] - ref["t_s"][-1]) < 0.05  # both end 20 m past the exit gate
    # The sine with dwell at 4 A to the right, against the engine's run of that sine.
    env = gymnasium.make("tvdsim/SineDwell-v0", speed_kmh=80.0)
    task = env.unwrapped.task
    t, y, r, _ = episode_trace(env, options={"amplitude_a": 4.0})
    amplitude = float(abs(task.signed_amplitude_deg[0]))
    direction = "Left" if task.signed_amplitude_deg[0] > 0 else "Right"
    text = task.scene_ron().replace("dwell_s: 0.5", f"dwell_s: 0.5, amplitude_deg: {amplitude!r}, direction: {direction}")
    ref = tvdsim.run(tvdsim.Scene.from_ron(text).with_params({"output.sample_every_s": 0.02})).telemetry
    assert np.abs(r).max() > 10.0
    assert np.abs(r - np.interp(t, ref["t_s"], ref["yaw_rate_degps"])).max() < 0.05
    assert np.abs(y - np.interp(t, ref["t_s"], ref["y_m"])).max() < 0.01


# ---- the learning check -------------------------------------------------------------------------

#: The linear policy's inputs, scaled: yaw-rate error over 0.05 rad/s and sideslip over 0.05 rad.
SCALES = np.array([0.05, 0.05])


def policy_actions(theta: np.ndarray, obs: np.ndarray) -> np.ndarray:
    """a = clip(theta . [e / 0.05, beta / 0.05], -1, 1), per car: theta (n, 2), obs (n, 9+)."""
    x = obs[:, :2].astype(np.float64) / SCALES
    return np.clip(np.sum(theta * x, axis=1), -1.0, 1.0)[:, None].astype(np.float32)


def returns_of(venv, theta: np.ndarray, seeds: list[int]) -> np.ndarray:
    """Each car's return over its first episode (car i: theta[i], seed seeds[i])."""
    n = venv.num_envs
    obs, _ = venv.reset(seed=seeds)
    total = np.zeros(n)
    done = np.zeros(n, dtype=bool)
    while not done.all():
        obs, r, term, trunc, _ = venv.step(policy_actions(theta, obs))
        total += np.where(done, 0.0, r)
        done |= term | trunc
    return total


def cross_entropy(venv, iterations=5, population=8, episodes=4, seed=0):
    """Cross-entropy search over the two gains: each iteration `population` draws from a
    Gaussian, each on the same `episodes` training seeds, the best quarter refits the Gaussian.
    Returns the mean's history and each iteration's mean elite return."""
    rng = np.random.default_rng(seed)
    mean, std = np.zeros(2), np.array([1.0, 1.0])
    curve = []
    for it in range(iterations):
        thetas = rng.normal(mean, std, size=(population, 2))
        seeds = [1000 * it + k for k in range(episodes)] * population
        r = returns_of(venv, np.repeat(thetas, episodes, axis=0), seeds)
        score = r.reshape(population, episodes).mean(axis=1)
        elite = thetas[np.argsort(score)[-max(2, population // 4):]]
        mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.05
        curve.append(float(np.sort(score)[-max(2, population // 4):].mean()))
    return mean, curve


def test_a_cross_entropy_search_of_a_linear_policy_beats_the_passive_rav_tvd_car():
    start = time.perf_counter()
    venv = gymnasium.make_vec("tvdsim/YawTrack-v0", num_envs=32, vectorization_mode="vector_entry_point",
                              driveline="Rav-TVD", episode_s=4.0)
    theta, curve = cross_entropy(venv)
    held_out = [90_000 + k for k in range(32)]
    learned = returns_of(venv, np.tile(theta, (32, 1)), held_out)
    passive = returns_of(venv, np.zeros((32, 2)), held_out)
    took = time.perf_counter() - start
    print(f"theta {theta}, curve {curve}, learned {learned.mean():.4f}, passive {passive.mean():.4f}, {took:.1f} s")
    # The learned gains feed the yaw-rate error back with the sign that helps.
    assert theta[0] > 0.2
    # A clear margin: at least a quarter less cost on the held-out seeds, and better on most.
    assert learned.mean() > 0.75 * passive.mean(), (learned.mean(), passive.mean())
    assert np.mean(learned > passive) >= 0.75
