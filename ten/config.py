"""Typed configuration of the Task Execution Node (all units SI unless noted)."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from agent.core.robot import PLANNER_ANG_ACC, TURTLEBOT3_BURGER as _BASE


@dataclass
class TebConfig:
    """Timed-elastic-band weights and shape."""
    horizon: float = 3.0            # m of global path the band covers
    pose_spacing: float = 0.15      # m between band poses (initial / re-sampled)
    min_poses: int = 4              # poses in the shortest band
    max_poses: int = 24             # poses in the longest band
    dt_min: float = 0.02            # s, lower bound of each time interval
    dt_max: float = 2.0             # s, upper bound of each time interval
    w_smooth: float = 2.0           # smoothness ||x_{k+1} - 2 x_k + x_{k-1}||^2
    w_obstacle: float = 60.0        # obstacle potential phi(d)
    w_velocity: float = 0.3         # v^2/vmax^2 + w^2/wmax^2 (thesis Eq. 3.11)
    w_limits: float = 400.0         # penalty for exceeding v, w, a limits
    w_time: float = 1.0             # time optimality sum(dT)
    w_kinematic: float = 400.0      # non-holonomic diff-drive constraint
    w_forward: float = 5.0          # prefer driving forward over reversing
    obstacle_clearance: float = 0.20  # m, centre-to-obstacle distance below which phi > 0
    iterations: int = 25            # L-BFGS iterations per control cycle


@dataclass
class TenConfig:
    """Everything the TEN needs; the launcher may override fields."""
    # robot and limits
    robot_radius: float = _BASE.radius  # m, TurtleBot3 burger footprint radius (agent.core.robot)
    max_vel: float = _BASE.max_lin   # m/s (the base's, agent.core.robot)
    max_ang: float = _BASE.max_ang   # rad/s (the base's)
    max_acc: float = _BASE.max_lin_acc  # m/s^2 linear acceleration limit (the base's)
    max_ang_acc: float = PLANNER_ANG_ACC  # rad/s^2: a planning margin below the base's 6.0
    # mapping / costmap
    resolution: float = 0.05        # m/cell
    map_size: float = 40.0          # m, square map centred on the first pose (the largest map)
    map_fit: bool = True            # a floor plan (/map/rooms) known at the first scan sizes the map to it (issue N:
    #                                 every map, costmap and frontier pass then runs on the building's cells only)
    map_fit_margin: float = 2.0     # m of map kept beyond the floor plan's outline (and the robot) on every side
    lidar_max_range: float = 3.5    # m, beams at/over this are free-space only
    l_occ: float = 0.85             # log-odds added at a hit
    l_free: float = -0.4            # log-odds added along a free ray
    l_min: float = -4.0             # log-odds clamp low
    l_max: float = 4.0              # log-odds clamp high
    occ_threshold: float = 0.6      # log-odds above = occupied
    free_threshold: float = -0.4    # log-odds below = free
    inflation_radius: float = 0.45  # m from obstacle where the cost band ends
    lethal_margin: float = 0.01     # m added to robot radius for lethal cells
    cost_scale: float = 6.0         # weight added at the inscribed radius
    cost_decay: float = 8.0         # 1/m exponential decay of the band
    unknown_cost: float = 0.5       # weight added to unknown cells (optimistic planning)
    plan_wall_cost: float = 20.0    # weight added to unknown cells on a floor-plan wall (no door): ~0.25 m of wall = 5 m of detour
    map_publish_period: float = 1.0  # s
    costmap_period: float = 0.5     # s between costmap rebuilds (when the map changed)
    # planning
    replan_period: float = 1.0      # s
    max_expansions: int = 0         # A* cap, 0 = grid size
    shortcut: bool = True           # line-of-sight shortcut of the global path
    # control
    controller: str = "teb"         # teb | pure_pursuit
    control_rate: float = 10.0      # Hz
    lookahead: float = 0.35         # m, pure pursuit
    teb: TebConfig = field(default_factory=TebConfig)
    approach_dist: float = 0.30     # m, switch to precise final approach inside this
    xy_tolerance: float = 0.03      # m goal tolerance
    yaw_tolerance_deg: float = 2.0  # deg goal tolerance
    # goals
    standoff_margin: float = 0.15   # m between robot surface and object surface
    goal_search_radius: float = 1.5  # m, how far to look for a reachable viewing pose
    close_enough: float = 0.5       # m robot surface to object: a final approach blocked this near counts as arrived
    # motion primitives (defaults when the directive gives no amount)
    default_rotate_deg: float = 90.0  # deg
    default_drive_m: float = 0.5    # m
    primitive_ang_tol_deg: float = 1.0  # deg
    primitive_lin_tol: float = 0.01  # m
    # recovery
    recovery_tries: int = 3         # attempts before FAILED
    subgoal_recovery_tries: int = 1  # attempts on a route sub-goal before it is dropped for another
    search_recovery_tries: int = 0   # same for an exploration sub-goal: 0 = drop it at once for the next frontier
    progress_window: float = 6.0    # s without progress before "blocked"
    progress_min: float = 0.10      # m of progress expected per window
    backup_dist: float = 0.15       # m backed up in recovery
    spin_angle_deg: float = 360.0   # deg rotate-in-place clearing
    # safety
    stale_timeout: float = 0.5      # s, cmd/odom/scan older than this -> zero
    stop_margin: float = 0.05       # m beyond the robot radius for the scan stop
    stop_corridor: float = 0.02     # m added to the robot radius for the corridor half-width
    # search (find intent with an object not seen yet)
    find_search: bool = True        # search (explore) for a find target not seen yet; False = fail at once
    status_period: float = 0.5      # s, status while active
    navigate_search: bool = True    # a navigate directive whose target is unknown searches for it too
    # search for unseen objects (Hi-Nav style map-guided exploration)
    search_guidance: str = "interest"  # interest | frontier (ablation: plain nearest-frontier exploration)
    search_time_limit: float = 600.0  # s of bus time before a search gives up
    relevance_backend: str = "prior"  # prior | minilm (label similarity for related objects)
    frontier_min_size: float = 0.6  # m, shorter frontier clusters are ignored
    frontier_reach: float = 0.6     # m, a frontier counts when a reachable cell lies this close
    frontier_gain_radius: float = 1.5  # m, information gain = unknown area within this square half-width
    frontier_min_gain: float = 0.75    # m², frontiers revealing less are taken only when no other is left
    frontier_gain_weight: float = 1.0  # m of detour per m² of unknown area a frontier may reveal
    frontier_gain_cap: float = 6.0     # m², gain counted at most this much
    scan_spacing: float = 2.5       # m, a surround scan is made on arrival farther than this from earlier scans
    scan_min_unseen: float = 2.0    # m² of free floor in sight, never in a camera frame, that a scan must add (else skipped)
    scan_unseen_radius: float = 4.0  # m, how far around the robot that unseen floor is counted
    reselect_period: float = 2.0    # s between re-choosing the exploration goal while driving
    subgoal_tolerance: float = 0.25  # m, an exploration / route sub-goal counts as reached inside this
    isom_lambda: float = 255.0      # Hi-Nav Eq. 1 λ
    isom_alpha: float = 1.0         # Hi-Nav Eq. 1 α: edge down-weighting exponent of w(u)
    isom_range: float = 5.0         # m, cells farther from the camera are not updated
    isom_frame_share: float = 0.25  # frame-level score = this x the frame's best mask relevance (cells outside masks)
    hotspot_sigma: float = 2.0      # cells, Gaussian smoothing before the hotspot analysis
    hotspot_top_p: float = 0.1      # top fraction of non-zero smoothed scores that are hotspot candidates
    hotspot_gamma: float = 2.0      # weight exponent of the hotspot centroid
    hotspot_min_score: float = 40.0  # ISOM units (0..255), weaker regions are not hotspots
    hotspot_visited_radius: float = 1.5  # m, a hotspot this close to a visited one is done
    interest_gain: float = 8.0      # m of detour a fully interesting frontier (score 1) is worth
    room_weight: float = 5.0        # m of detour: toward a frontier among objects of the named room (or away from another room's)
    support_bonus: float = 3.0      # m of detour a look at a table / desk / shelf side is worth (small targets, interest mode)
    room_radius: float = 3.0        # m, the remembered object nearest a frontier within this tells its room
    room_order: bool = True         # interest mode with a floor plan: after any named room, cover the plan's rooms
    #                                 one at a time, best unseen floor per metre first (issue N: no pocket-chasing)
    room_prior_share: float = 0.8   # share of targets assumed in the rooms their ROOM_PRIOR names (gen scenes misplace ~20 %)
    room_distance_offset: float = 3.0  # m added to the distance to a room (unseen m² per (d + this) m)
    room_covered_share: float = 0.2    # a room stood in with at most this share of its floor unseen by the camera is searched
    room_min_unseen: float = 1.5    # m² of unseen floor below which a room is not worth entering
    room_cover_m_per_m2: float = 0.5  # m driven per m² of unseen floor to cover a room (a ~2 m camera swath;
    # office_1 of gen 103, 19.8 m², took 49 s at 0.16 m/s = 0.4 m/m²)
    hotspot_min_unseen: float = 0.5  # m² of floor hidden near a hotspot below which it is done (all of it was in view)
    # route directions (plan concepts of the dialogue-navigation paper)
    route_probe: float = 5.0        # m, how far the place classifier looks for available directions
    route_side_min: float = 1.6     # m from the robot a side opening must reach to be a direction
    route_branch_width: float = 1.2  # m, side openings narrower than this are doors, not branches
    route_forward_min: float = 1.0  # m of free hallway ahead for "forward" to be available
    route_step: float = 1.2         # m, forward sub-goal spacing while driving down a hallway
    route_votes: int = 5            # classifications kept for the majority decision
    route_majority: int = 3         # votes needed to accept a place
    route_turn_advance: float = 1.5  # m driven into a new hallway after a turn before classifying again
    route_goal_max: float = 25.0    # m, the longest leg driven looking for a place
    route_stuck_time: float = 45.0  # s without 0.3 m of motion before a route gives up
    # faults (issue K): a sensor that stops stops the robot, pauses the task, and fails it if it stays lost
    scan_loss_timeout: float = 0.35  # s without /scan (5 Hz lidar: 1.75 periods) -> stop, fault
    odom_loss_timeout: float = 0.25  # s without /odom (20 Hz) -> stop, fault
    tf_loss_timeout: float = 0.25   # s without any /tf transform (20 Hz) -> stop, fault
    fault_fail_after: float = 2.0   # s a lost sensor may stay lost (robot held at zero, task paused) before the task fails
    status_heartbeat_period: float = 1.0  # s, /ten/status is republished at least this often, even when idle
    # bounds the TEN enforces on every directive, whoever sent it (the LLMNode's own limits: agent/llm/config.py)
    max_move_m: float = 5.0         # m, longest forward/backward move of one directive (LlmConfig.max_move_m)
    max_rotate_deg: float = 720.0   # deg, largest rotation of one directive (LlmConfig.max_rotate_deg)
    max_duration_s: float = 600.0   # s, longest duration / timeout a directive may carry
    max_sequence_steps: int = 20    # steps in one sequence directive (nested sequences count their steps)

    def validate(self) -> "TenConfig":
        """Raise ValueError naming the first bad fault / bound field; returns self for chaining."""
        for name in ("scan_loss_timeout", "odom_loss_timeout", "tf_loss_timeout", "fault_fail_after",
                     "status_heartbeat_period", "max_move_m", "max_rotate_deg", "max_duration_s", "control_rate", "status_period",
                     "room_cover_m_per_m2"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v <= 0:
                raise ValueError(f"TenConfig.{name} must be a finite number > 0, got {v!r}")
        if not isinstance(self.map_fit, bool):
            raise ValueError(f"TenConfig.map_fit must be a bool, got {self.map_fit!r}")
        m = self.map_fit_margin
        if isinstance(m, bool) or not isinstance(m, (int, float)) or not math.isfinite(m) or m < 0:
            raise ValueError(f"TenConfig.map_fit_margin must be a finite number >= 0, got {m!r}")
        if isinstance(self.max_sequence_steps, bool) or not isinstance(self.max_sequence_steps, int) \
                or self.max_sequence_steps < 1:
            raise ValueError(f"TenConfig.max_sequence_steps must be an int >= 1, got {self.max_sequence_steps!r}")
        return self
