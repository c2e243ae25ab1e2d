# ppo_fine_ct_hidden.yaml with the first look-ahead point's direction (two entries), for the
# hidden-heading recipes' loss of the floor pulse at its first corner, where they turn at a
# quarter of the wheels' range and p_ref runs away up the new line. A lever, off in the
# shipped files (docs/LEVERS.md).
base: ppo_fine_ct_hidden.yaml
default:
  lookahead_direction_m: 0.01   # r / max(|r|, 10 mm) of the point 0.5 s ahead of p_ref
