name: "a flow map whose value looks like a quote: {a:' ..."
gains: {a:'[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[}
