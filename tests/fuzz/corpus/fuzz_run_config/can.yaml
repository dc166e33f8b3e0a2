arm: {backend: can}
