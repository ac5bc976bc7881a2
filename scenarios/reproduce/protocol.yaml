# The reproduction's pre-registered protocol (issue 15; docs/reproduction.md, "Protocol").
#
# Everything `colornav reproduce` tests is written here before it runs: the seed sets, the
# statistics, the brains (variants) with their training and test worlds (scenario files, by path
# relative to this file), and per claim the paper's words, the metric, the threshold and direction and the
# nulls. Choose anything on the tuning seeds; the confirmation seeds are for the reported run
# only. If a default changes after a confirmation run, the next confirmation takes fresh seeds:
# move the old set to seeds.retired (the loader refuses a confirmation that reuses one) and keep
# both runs' claims.json in docs/reproduction.md's record.
#
# A verdict is "pass" when the whole 95% interval lies on the claim's side of the threshold,
# "fail" when it lies wholly on the other side, "inconclusive" otherwise. A null is a brain that
# lacks the ability the claim names ("control": the untrained brain of each seed); a metric that
# passes for a null cannot tell the ability apart. A reference is a brain that has it, shown
# beside an ablation claim.
version: 1

seeds:
  tuning: "0:40"
  confirmation: "100:140"
  retired: []  # earlier confirmation sets ("START:STOP"): the confirmation may not reuse them

bootstrap:
  resamples: 4000
  seed: 20240605
  confidence: 0.95

# passes per training stage (stages not listed: as in their scenario file)
repeats:
  hexagon-ring: 1
  wide-ring: 2
  narrow-ring: 2
  blocks: 1
  hexagon-ring-final: 2
  targets: 2

variants:
  main:
    label: "{preset} preset"
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml}
  u-frozen:
    label: "ablation: PI proximity learning off (u frozen at u(0), eq. 10 off)"
    brain: {ablation: proximity_frozen}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {spatial: ../spatial.yaml}
  no-proximity:
    label: "ablation: PI proximity off in attraction (AR takes its column's mean u; D28)"
    brain: {ablation: proximity_ar}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {targets: ../targets.yaml, spatial: ../spatial.yaml}
  no-colour:
    label: "ablation: CI/AR/RR learning off"
    brain: {ablation: colour}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {targets: ../targets.yaml, spatial: ../spatial.yaml}
  corridors-only:
    label: "null: trained on the corridors only (never touched a target)"
    train: [../corridors.yaml]
    tests: {targets: ../targets.yaml, spatial: ../spatial.yaml}
  swapped:
    label: "hue meanings swapped (swapped.yaml)"
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml}
    test_stage: {targets: targets}
  literal:
    label: "literal preset (the paper's values)"
    brain: {preset: literal}
    inherit: false
    skip_when_preset: literal
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml}
  # --- nulls of issue 15 item 3 (docs/model.md D33): a brain that cannot tell hues apart, and
  # two drivers that are no brain at all (colornav.reproduce.null_agents); each runs the same
  # passes and tests as the brain it stands beside, its control the untrained brain of the seed
  hue-blind:
    label: "null: hue-blind brain (every object seen has one hue; learns from contacts)"
    brain: {ablation: hue_blind}
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml}
  random:
    label: "null: random walk (turns uniform on +-max_turn, no sensing, no learning)"
    agent: random
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml}
  avoider:
    label: "null: hue-blind reactive avoider (turns away from every object, no learning)"
    agent: avoider
    train: [../corridors.yaml, ../targets.yaml]
    tests: {transfer: ../transfer.yaml, targets: ../targets.yaml, spatial: ../spatial.yaml}
  hue-blind-swapped:
    label: "null: hue-blind brain trained on swapped.yaml"
    brain: {ablation: hue_blind}
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml}
    test_stage: {targets: targets}
  random-swapped:
    label: "null: random walk in swapped.yaml"
    agent: random
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml}
    test_stage: {targets: targets}
  avoider-swapped:
    label: "null: hue-blind reactive avoider in swapped.yaml"
    agent: avoider
    train: [../swapped.yaml]
    tests: {targets: ../swapped.yaml}
    test_stage: {targets: targets}

# claims 1-5 of `main` are also evaluated on this variant (claims_literal.json)
side_by_side: literal

claims:
  - id: "1a"
    group: "1"
    paper: &paper1 >-
      "After several collisions (Fig. 6 (a)), the robot develops a more efficient trajectory
      (Fig. 6 (b)) where it drives suitably the vehicle inside large corridors ... Fig. 6(c)
      shows a trajectory with only two collisions."
    statement: >-
      Obstacle avoidance is learned: last corridor pass has at most 25% of the first pass's
      collisions per 1000 iterations
    metric: last_over_first
    description: >-
      median over seeds of (collisions/1000, last pass) / (collisions/1000, first pass)
    variant: main
    test: training
    threshold: 0.25
    direction: "<="
    nulls: [literal, random, avoider]
  - id: "1b"
    group: "1"
    paper: *paper1
    statement: The last corridor pass has at most 2 collisions per 1000 iterations
    metric: last_pass_collisions
    description: median over seeds of collisions per 1000 iterations in the last corridor pass
    variant: main
    test: training
    threshold: 2.0
    direction: "<="
    nulls: [literal, random, avoider]
  - id: "1c"
    group: "1"
    paper: *paper1
    statement: >-
      The robot keeps travelling through the corridors (no circling in place): the last pass
      visits at least half as large a share of the free area as the first pass
    metric: coverage_ratio
    description: >-
      median over seeds of coverage(last pass) / coverage(first pass), coverage =
      cells_visited / free cells (cells one robot diameter wide)
    variant: main
    test: training
    threshold: 0.5
    direction: ">="
    nulls: [literal, random, avoider]
  - id: "2"
    group: "2"
    paper: >-
      "... evidence the generalization capacity for navigation in distinct environments."
    statement: >-
      Generalisation: in the unseen transfer rooms, learning off, the trained brain has at most
      50% of the control's collisions per 1000 iterations
    metric: transfer_ratio
    description: >-
      median over seeds of (collisions trained + 1) / (collisions control + 1) in ../transfer.yaml
    variant: main
    test: transfer
    threshold: 0.5
    direction: "<="
    nulls: [literal, random, avoider]
  - id: "3a"
    group: "3"
    paper: &paper3 >-
      "The robot needs touching two or three times each target until it reactively seeks them."
    statement: Reactive target seeking appears after at most 3 attractive contacts
    metric: contacts_before_seeking
    description: >-
      median over seeds of the attractive contacts during training before the first reactive
      capture
    variant: main
    test: training
    threshold: 3.0
    direction: "<="
    nulls: [no-colour, u-frozen, literal, hue-blind, random, avoider]
  - id: "3b"
    group: "3"
    paper: *paper3
    statement: >-
      After training, learning off, captures per 1000 iterations are at least 3x the control's
      (targets world)
    metric: capture_ratio
    description: >-
      median over seeds of [(captures + 1) per iteration with a target left] trained / the same
      for the control
    variant: main
    test: targets
    threshold: 3.0
    direction: ">="
    nulls: [no-colour, corridors-only, literal, hue-blind, random, avoider]
  - id: "3b-swapped"
    group: "3"
    paper: *paper3
    statement: >-
      With the hue meanings swapped, captures per 1000 iterations are at least 3x the control's
    metric: capture_ratio
    description: as claim 3b, in the swapped targets world
    variant: swapped
    test: targets
    threshold: 3.0
    direction: ">="
    nulls: [control, hue-blind-swapped, random-swapped, avoider-swapped]
  - id: "4"
    group: "4"
    paper: &paper4 >-
      "... it learns to discriminate distinct classes of objects (attractive and repulsive)";
      no colour is special.
    statement: >-
      Object discrimination by hue: the ratio of attractive to repulsive contacts is at least
      5x the control's (targets world, learning off)
    metric: discrimination_ratio
    description: >-
      median over seeds of [(captures+1)/(collisions+1)] trained / the same for the control
      (1 for a seed that touches nothing)
    variant: main
    test: targets
    threshold: 5.0
    direction: ">="
    nulls: [control, no-colour, corridors-only, literal, hue-blind, random, avoider]
  - id: "4-swapped"
    group: "4"
    paper: *paper4
    statement: >-
      With the hue meanings swapped (swapped.yaml), discrimination is learned to the same
      threshold (at least 5x the control's attractive/repulsive contact ratio)
    metric: discrimination_ratio
    description: as claim 4, in the swapped targets world
    variant: swapped
    test: targets
    threshold: 5.0
    direction: ">="
    nulls: [control, hue-blind-swapped, random-swapped, avoider-swapped]
  # one claim per two-target stage of the spatial world: 5-<stage>
  - id: "5"
    group: "5"
    paper: &paper5 >-
      "The trajectory exhibited at Fig. 7 (b) indicates that the robot behavior prioritises the
      closest object ... (d) ... indicates the preference for the closest object."
    statement: >-
      Spatial discrimination ({stage}): the closer target is captured first in at least 80% of
      seeds (chance 50%)
    metric: nearest_first
    description: >-
      share of seeds whose first capture (learning off) is the target nearest the start
    variant: main
    test: spatial
    threshold: 0.8
    direction: ">="
    nulls: [control, no-colour, u-frozen, corridors-only, literal, random, avoider]
  # one claim per one-target stage of the spatial world: 5-<stage>
  - id: "5-alone"
    group: "5"
    paper: *paper5
    statement: >-
      Spatial discrimination ({stage}): the far target alone, at the same place, is captured
      in at least 80% of seeds (a choice, not blindness)
    metric: alone_captured
    description: share of seeds capturing the lone target (learning off)
    variant: main
    test: spatial
    threshold: 0.8
    direction: ">="
    nulls: [control, no-colour, u-frozen, corridors-only, literal, random, avoider]
  - id: "6a"
    group: "6"
    paper: &paper6 >-
      "... neuron models with inner dynamics provide the learning of spatial proximity concept,
      which makes possible ... prioritising the attractive closest objects."
    statement: >-
      With PI proximity learning off (u frozen at u(0); eq. 10 off), the closer-first
      preference of claim 5 falls towards chance
    metric: nearest_first_pairs
    description: >-
      share of (seed, arrangement) pairs whose first capture (learning off) is the nearer
      target, as in claim 5 (no capture counts as not nearer-first), seeds resampled with
      their arrangements; passes at <= 0.65 (chance 0.5)
    variant: u-frozen
    test: spatial
    threshold: 0.65
    direction: "<="
    nulls: [control, no-colour, random, avoider]
    references: [main]
  - id: "6a-distance"
    group: "6"
    paper: *paper6
    statement: >-
      With only the distance taken out of attraction (ablation proximity_ar: AR takes its
      column's mean u, docs/model.md D28), the closer-first preference falls towards chance,
      i.e. the learned proximity code, not the nearer target's larger image, carries it
    metric: nearest_first_captured_pairs
    description: >-
      share of nearest-first captures among the (seed, arrangement) pairs with a capture,
      ablated brain, seeds resampled with their arrangements; passes at <= 0.65 (chance 0.5)
    variant: no-proximity
    test: spatial
    threshold: 0.65
    direction: "<="
    nulls: [no-colour, corridors-only, random, avoider]
    references: [main]
  - id: "6b"
    group: "6"
    paper: *paper6
    statement: >-
      With CI/AR/RR learning off, the hue discrimination of claim 4 falls to the control
    metric: discrimination_ratio
    description: "as claim 4 for the ablated brain; passes at <= 2 (control: 1)"
    variant: no-colour
    test: targets
    threshold: 2.0
    direction: "<="
    nulls: [literal, hue-blind, random, avoider]
    references: [main]
