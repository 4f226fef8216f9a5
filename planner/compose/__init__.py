"""Motions composed of plans: runs of legs through pass-through waypoints (`pass_through`) and
task-space paths, their legs timed along the path and joined to the plans of the stretches
between them (`task_paths`). `planner.pipeline.plan` calls them; they call it back through the
`planner` argument they are given, so this room sits below the pipeline."""
