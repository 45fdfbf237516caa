"""Frame ids (REP 105: world -> odom -> base_link; sensors hang off base_link)."""
WORLD = "world"            # the simulator's fixed frame, arena centre, for ground truth
ODOM = "odom"
BASE_LINK = "base_link"
CAMERA = "camera"          # optical axis along +x of base_link (as the Webots driver)


def ir(name: str) -> str:
    """The frame of an IR sensor is its name, as in both e-puck drivers (`ps0`..`ps7`)."""
    return name
