"""Figures. Each module draws from scenarios or finished run folders, never from the training loop:
`scene` (the world, the robot and its rays), `runs` (trajectories, learning curves), `sweep`
(curves over seeds). Modules use matplotlib's `Figure` directly (Agg, no pyplot state), so
importing this package stays cheap."""
