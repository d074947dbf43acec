log:
  format: kuka
  time_unit: ms
  columns: {t: Time}
