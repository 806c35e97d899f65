# Example stick profile (docs/stick.md). Write your own with
#   cybercue cockpit --calibrate --out stick.yaml
# which measures centre/min/max and the direction on your device.
device: ""        # "": the first joystick SDL sees; or a name substring ("Thrustmaster"), or a 32-hex-digit SDL GUID
axis: 0           # SDL axis index (0 is usually the roll / X axis)
invert: false     # true when pushing right gives a negative raw value
gain: 10      # degrees of u per full deflection (a simulated pilot peaks near 4 deg)
deadband: 0       # fraction of the half-range treated as zero, rescaled outside
centre: 0         # raw SDL value at rest
min: -32768       # raw SDL value at full left
max: 32767        # raw SDL value at full right
