name: x
tissue: {nodes: [3, 3, 1]}
