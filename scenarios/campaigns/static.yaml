# Static campaign: poles, a wall with a gap and a forest's first tree placed on the
# nominal path, 150 encounters per scenario with SAA-off twins. Fly with
# scripts/campaign.
scenarios:
  - static_pole.yaml
  - static_wall.yaml
  - static_forest.yaml
repeats: 150
twins: true
