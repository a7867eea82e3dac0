# Long validation runs (label validate), kept out of make test.
