# rosdep keys this package needs that rosdistro's rosdep/python.yaml does not hold (checked 2026-12-22).
# Use on a Jazzy install:
#   echo "yaml file://$PWD/config/rosdep/hydraulic_loading.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/10-hydraulic-loading.list
#   rosdep update && rosdep install --from-paths . --ignore-src -y
python3-rainflow-pip:
  debian:
    pip:
      packages: [rainflow]
  ubuntu:
    pip:
      packages: [rainflow]
