# ppo_fine_integral.yaml with the heading error hidden (as ppo_hidden_heading.yaml): the fine
# inputs and the integral for the hidden-heading policy's steady offset of 0.3-0.4 mm. A lever, off in the
# shipped files (docs/LEVERS.md).
base: ppo_fine_integral.yaml
default:
  hide_entries: [8]
