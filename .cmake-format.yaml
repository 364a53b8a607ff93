# cmake-format settings (pre-commit hook `cmake-format`).
format:
  line_width: 100
  tab_size: 2
  dangle_parens: false
markup:
  enable_markup: false
