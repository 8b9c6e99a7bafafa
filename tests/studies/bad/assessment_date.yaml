study: bad-date
assessment:
  date: 2026-13-01
