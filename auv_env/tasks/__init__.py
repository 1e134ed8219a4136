"""Control tasks: one module per task (references, observation, reward, termination, metrics)."""

from auv_env.tasks.base import ObservationSpec, Task, TaskStep
from auv_env.tasks.depth_heading import DepthHeadingTask
from auv_env.tasks.path_following import PathFollowingTask
from auv_env.tasks.station_keeping import StationKeepingTask
from auv_env.tasks.waypoint import WaypointTask

TASKS = {
    "waypoint": WaypointTask,
    "path_following": PathFollowingTask,
    "depth_heading": DepthHeadingTask,
    "station_keeping": StationKeepingTask,
}

__all__ = ["TASKS", "DepthHeadingTask", "ObservationSpec", "PathFollowingTask", "StationKeepingTask", "Task",
           "TaskStep", "WaypointTask"]
