study: t
cockpit:
  ? tilt_deg:	:
  radius_mm: 190
